# SPDX-License-Identifier: Apache-2.0
# mpar_add_component(<target> CLASS <ns::Class> EXECUTABLE <name> SOURCES ... [LIBS ...])
#
# Builds a component as a shared library that registers <ns::Class> when loaded (for
# mpar_container), a standalone executable <name> running just that component, and an entry in
# the component index that containers use to find the library by class name.
include_guard(GLOBAL)

set_property(GLOBAL PROPERTY MPAR_COMPONENT_INDEX_ENTRIES "")

function(mpar_add_component target)
  cmake_parse_arguments(ARG "" "CLASS;EXECUTABLE" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_CLASS OR NOT ARG_EXECUTABLE)
    message(FATAL_ERROR "mpar_add_component(${target}): CLASS and EXECUTABLE are required")
  endif()
  add_library(${target} SHARED ${ARG_SOURCES})
  target_link_libraries(${target} PUBLIC mpar::runtime ${ARG_LIBS} PRIVATE mpar::defaults)
  install(TARGETS ${target} LIBRARY DESTINATION lib)

  add_executable(${ARG_EXECUTABLE} ${MPAR_RUNTIME_DIR}/tools/component_main.cpp)
  target_compile_definitions(${ARG_EXECUTABLE} PRIVATE MPAR_COMPONENT_CLASS="${ARG_CLASS}"
                                                       MPAR_COMPONENT_DEFAULT_NAME="${ARG_EXECUTABLE}")
  # Nothing in main() names a symbol of the component library: keep it linked so that its
  # registrar runs.
  target_link_options(${ARG_EXECUTABLE} PRIVATE -Wl,--no-as-needed)
  target_link_libraries(${ARG_EXECUTABLE} PRIVATE ${target} mpar::runtime mpar::defaults)
  install(TARGETS ${ARG_EXECUTABLE} RUNTIME DESTINATION bin)

  set_property(GLOBAL APPEND_STRING PROPERTY MPAR_COMPONENT_INDEX_ENTRIES "${ARG_CLASS} lib/$<TARGET_FILE_NAME:${target}>\n")
endfunction()

# Writes <build>/share/mpar/component_index.txt (and its install copy): "class lib/libX.so" lines.
function(mpar_write_component_index)
  get_property(content GLOBAL PROPERTY MPAR_COMPONENT_INDEX_ENTRIES)
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/share/mpar/component_index.txt CONTENT "${content}")
  install(FILES ${CMAKE_BINARY_DIR}/share/mpar/component_index.txt DESTINATION share/mpar)
endfunction()
