# Integration tests: launch files, interop with a second DDS stack, recorded topics.
mpar_add_gtest(test_launch SOURCES launch/test_launch.cpp LIBS mpar::runtime TIMEOUT 240)
target_compile_definitions(test_launch PRIVATE MPAR_TEST_LAUNCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/launch")
add_dependencies(test_launch mpar_launch mpar_container rt_test_talker rt_test_relay rt_test_faulty
                 mpar_rt_test_talker mpar_rt_test_relay mpar_rt_test_faulty)
add_subdirectory(cyclone_interop)
