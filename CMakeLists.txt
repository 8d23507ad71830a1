# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.22)
# C is enabled for PCL's CMake config (MPI C target) and the Cyclone DDS interop peer.
project(mpar VERSION 0.1.0 LANGUAGES C CXX)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/components/runtime/cmake)
include(mpar_defaults)
enable_testing()

set(MPAR_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(MPAR_PARAMS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/params)

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/mpar)
foreach(dir params bringup)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${dir} ${CMAKE_BINARY_DIR}/share/mpar/${dir} SYMBOLIC)
endforeach()

add_subdirectory(idl)
add_subdirectory(components)
# Integration tests (and the pipeline benchmarks that drive the same bringups).
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
install(DIRECTORY params bringup DESTINATION share/mpar)
install(FILES package.xml DESTINATION share/mpar)
# Headers, message headers and the exported CMake config (find_package(mpar)).
include(components/runtime/cmake/mpar_install.cmake)
# Library types and mpar::defaults linkage, checked over every target.
include(components/runtime/cmake/mpar_library_rules.cmake)
