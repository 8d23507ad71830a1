# SPDX-License-Identifier: Apache-2.0
mpar_add_component(mpar_rt_test_talker CLASS mpar::rt_test::Talker EXECUTABLE rt_test_talker SOURCES components/talker.cpp)
mpar_add_component(mpar_rt_test_relay CLASS mpar::rt_test::Relay EXECUTABLE rt_test_relay SOURCES components/relay.cpp)
mpar_add_component(mpar_rt_test_faulty CLASS mpar::rt_test::Faulty EXECUTABLE rt_test_faulty SOURCES components/faulty.cpp)
mpar_add_component(mpar_rt_test_param_echo CLASS mpar::rt_test::ParamEcho EXECUTABLE rt_test_param_echo
  SOURCES components/param_echo.cpp)
# The launcher's parameter values (string values read as YAML, as ROS 2 launch does).
mpar_add_gtest(test_launch_params SOURCES test_launch_params.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../src/launch/launch_file.cpp
  LIBS mpar::runtime yaml-cpp)
target_include_directories(test_launch_params PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_compile_definitions(test_launch_params PRIVATE MPAR_TEST_LAUNCH_DIR="${MPAR_SOURCE_DIR}/tests/launch")
add_executable(rt_test_peer peer_main.cpp)
target_link_libraries(rt_test_peer PRIVATE mpar::runtime mpar::defaults)

mpar_add_gtest(test_runtime_names SOURCES test_names.cpp LIBS mpar::runtime)
mpar_add_gtest(test_runtime_parameters SOURCES test_parameters.cpp LIBS mpar::runtime)
mpar_add_gtest(test_runtime_messages SOURCES test_type_names.cpp test_cdr_golden.cpp LIBS mpar::runtime)
mpar_add_gtest(test_runtime_intra_process SOURCES test_intra_process.cpp LIBS mpar::runtime)
add_dependencies(test_runtime_intra_process rt_test_peer)
mpar_add_gtest(test_runtime_localhost SOURCES test_localhost.cpp LIBS mpar::runtime)
mpar_add_gtest(test_runtime_executor SOURCES test_executor.cpp LIBS mpar::runtime)
mpar_add_gtest(test_runtime_serialized SOURCES test_serialized.cpp LIBS mpar::runtime)
mpar_add_gtest(test_runtime_accept_best_effort SOURCES test_accept_best_effort.cpp LIBS mpar::runtime)
