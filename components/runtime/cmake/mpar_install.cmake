# SPDX-License-Identifier: Apache-2.0
# The installed package that other CMake / colcon packages use: public headers of every component,
# the generated message headers, and an exported CMake config with mpar::interfaces (the messages),
# mpar::runtime and mpar::conversions. A downstream package does
#   find_package(mpar REQUIRED)
#   target_link_libraries(app PRIVATE mpar::runtime mpar::interfaces)
# (tests/downstream is such a package; its test builds it with colcon against the install).
# Included by the top-level CMakeLists.txt after every component has been added.
include_guard(GLOBAL)
include(CMakePackageConfigHelpers)

set(MPAR_INSTALL_CMAKE_DIR share/mpar/cmake)

# Headers: every component's include/ folder, found by glob so that a new component is covered
# without editing this file. Each folder holds only mpar/<component>/..., so they merge without
# collisions under include/.
file(GLOB mpar_component_include_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/components/*/include)
foreach(dir IN LISTS mpar_component_include_dirs)
  if(IS_DIRECTORY ${dir})
    install(DIRECTORY ${dir}/ DESTINATION include)
  endif()
endforeach()

# Generated message headers (fastddsgen's <pkg>/msg/<Type>.h and PubSubTypes.h, and the type
# support headers <mpar/msgs/<pkg>/<Type>.hpp>), from the build tree (idl/CMakeLists.txt writes
# them to idl/gen). mpar::interfaces puts include/mpar_interfaces on the include path.
install(DIRECTORY ${PROJECT_BINARY_DIR}/idl/gen/ DESTINATION include/mpar_interfaces
        FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")

# Exported targets, named mpar::<name> outside as inside. Only libraries whose public link
# dependencies are either exported here or found by mparConfig.cmake may be listed.
set(mpar_exported_targets mpar_interfaces mpar_runtime mpar_conversions)
foreach(t IN LISTS mpar_exported_targets)
  string(REGEX REPLACE "^mpar_" "" export_name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${export_name})
  # Headers are installed under include/ (above); a target that only names its source folder
  # gets the installed one too.
  get_target_property(dirs ${t} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT "$<INSTALL_INTERFACE:include>" IN_LIST dirs)
    target_include_directories(${t} INTERFACE $<INSTALL_INTERFACE:include>)
  endif()
endforeach()
install(TARGETS ${mpar_exported_targets} EXPORT mparTargets
        LIBRARY DESTINATION lib ARCHIVE DESTINATION lib RUNTIME DESTINATION bin)
install(EXPORT mparTargets NAMESPACE mpar:: DESTINATION ${MPAR_INSTALL_CMAKE_DIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/mparConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/mparConfig.cmake
  INSTALL_DESTINATION ${MPAR_INSTALL_CMAKE_DIR}
  PATH_VARS MPAR_INSTALL_CMAKE_DIR)
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/mparConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/mparConfig.cmake ${PROJECT_BINARY_DIR}/cmake/mparConfigVersion.cmake
        DESTINATION ${MPAR_INSTALL_CMAKE_DIR})
