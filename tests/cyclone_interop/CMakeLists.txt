# SPDX-License-Identifier: Apache-2.0
# Cyclone DDS interop peer: a C program built with Cyclone's idlc from ROS 2-style IDL.
find_package(CycloneDDS QUIET)
find_program(CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT CYCLONE_IDLC)
  message(WARNING "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: interop test skipped")
  return()
endif()

set(types builtin_interfaces/msg/Time std_msgs/msg/Header sensor_msgs/msg/Image geometry_msgs/msg/Vector3
          geometry_msgs/msg/Quaternion geometry_msgs/msg/Transform geometry_msgs/msg/TransformStamped
          tf2_msgs/msg/TFMessage)
set(idl_out ${CMAKE_CURRENT_BINARY_DIR}/idl)
set(c_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(sources)
set(all_idl)
foreach(t IN LISTS types)
  list(APPEND all_idl ${idl_out}/${t}.idl)
  add_custom_command(OUTPUT ${idl_out}/${t}.idl
    COMMAND ${CMAKE_COMMAND} -DIN=${MPAR_IDL_DIR}/${t}.idl -DOUT=${idl_out}/${t}.idl -P ${CMAKE_CURRENT_SOURCE_DIR}/ros2_style_idl.cmake
    DEPENDS ${MPAR_IDL_DIR}/${t}.idl ${CMAKE_CURRENT_SOURCE_DIR}/ros2_style_idl.cmake VERBATIM)
endforeach()
foreach(t IN LISTS types)
  get_filename_component(dir ${t} DIRECTORY)
  get_filename_component(name ${t} NAME)
  add_custom_command(OUTPUT ${c_out}/${t}.c ${c_out}/${t}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${c_out}/${dir}
    COMMAND ${CYCLONE_IDLC} -x final -n false -I ${idl_out} -o ${c_out}/${dir} ${idl_out}/${t}.idl
    DEPENDS ${all_idl} VERBATIM)
  list(APPEND sources ${c_out}/${t}.c)
endforeach()

add_executable(cyclone_peer cyclone_peer.c ${sources})
target_include_directories(cyclone_peer PRIVATE ${c_out})
target_link_libraries(cyclone_peer PRIVATE CycloneDDS::ddsc)
set_target_properties(cyclone_peer PROPERTIES C_STANDARD 11)

mpar_add_gtest(test_cyclone_interop SOURCES test_cyclone_interop.cpp LIBS mpar::runtime TIMEOUT 120)
target_compile_definitions(test_cyclone_interop PRIVATE MPAR_CYCLONE_PEER="$<TARGET_FILE:cyclone_peer>")
add_dependencies(test_cyclone_interop cyclone_peer)
