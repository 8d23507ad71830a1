# SPDX-License-Identifier: Apache-2.0
# Integration tests: launch files, interop with a second DDS stack, recorded topics.
# Architecture rule first: middleware-free cores (tests/core_purity/).
add_subdirectory(core_purity)
mpar_add_gtest(test_launch SOURCES launch/test_launch.cpp LIBS mpar::runtime TIMEOUT 240)
target_compile_definitions(test_launch PRIVATE MPAR_TEST_LAUNCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/launch")
add_dependencies(test_launch mpar_launch mpar_container rt_test_talker rt_test_relay rt_test_faulty
                 mpar_rt_test_talker mpar_rt_test_relay mpar_rt_test_faulty rt_test_param_echo mpar_rt_test_param_echo)
add_subdirectory(cyclone_interop)
# Issue 15: the latency calibration on the simulated rig's time model.
add_subdirectory(latency)

# MCAP interop with the reference TypeScript implementation (npm: @mcap/core, @foxglove/rosmsg2-serialization).
find_program(MPAR_NODE node)
find_program(MPAR_NPM npm)
if(MPAR_NODE AND MPAR_NPM AND TARGET mpar_bag_interop_tool)
  add_test(NAME mcap_interop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_interop/run.sh $<TARGET_FILE:mpar_bag_interop_tool>)
  set_tests_properties(mcap_interop PROPERTIES TIMEOUT 300)
  # Interop, foreign bag: the planar bag rewritten by McapWriter alone, played into the pipeline.
  set(foreign_bag ${CMAKE_CURRENT_BINARY_DIR}/foreign/planar_wall_mcap_ts.mcap)
  add_test(NAME foreign_bag_rewrite
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_interop/run.sh --rewrite ${CMAKE_CURRENT_SOURCE_DIR}/data/planar_wall.mcap ${foreign_bag})
  set_tests_properties(foreign_bag_rewrite PROPERTIES TIMEOUT 300 FIXTURES_SETUP foreign_bag)
  mpar_add_gtest(test_foreign_bag SOURCES recorded_topics/test_foreign_bag.cpp
    LIBS mpar::runtime mpar::bag mpar::conversions opencv_core TIMEOUT 300)
  target_compile_definitions(test_foreign_bag PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
    MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
  add_dependencies(test_foreign_bag mpar_bag_player mpar_apriltag_detector mpar_planar_pose mpar_projection_planar)
  set_tests_properties(test_foreign_bag PROPERTIES FIXTURES_REQUIRED foreign_bag ENVIRONMENT_MODIFICATION
                       "MPAR_FOREIGN_BAG=set:${foreign_bag}")
  # Reader against every layout the MCAP spec allows, written by @mcap/core (issue 11 items 7-9).
  set(reader_matrix ${CMAKE_CURRENT_BINARY_DIR}/mcap_reader_matrix)
  add_test(NAME mcap_reader_matrix_corpus
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_interop/run.sh --reader-matrix ${reader_matrix})
  set_tests_properties(mcap_reader_matrix_corpus PROPERTIES TIMEOUT 300 FIXTURES_SETUP mcap_reader_matrix)
  mpar_add_gtest(test_mcap_reader_matrix SOURCES mcap_interop/reader_matrix_test.cpp LIBS mpar::bag yaml-cpp TIMEOUT 300)
  set_tests_properties(test_mcap_reader_matrix PROPERTIES FIXTURES_REQUIRED mcap_reader_matrix ENVIRONMENT_MODIFICATION
                       "MPAR_MCAP_READER_MATRIX=set:${reader_matrix}")
  # `mpar_bag info` on a summary with Statistics only (no Schema/Channel/ChunkIndex records).
  add_test(NAME mcap_reader_matrix_info COMMAND mpar_bag_cli info ${reader_matrix}/i_stats_only_summary.mcap)
  set_tests_properties(mcap_reader_matrix_info PROPERTIES FIXTURES_REQUIRED mcap_reader_matrix
                       PASS_REGULAR_EXPRESSION "Messages: +90\n.*Topic: /alpha \\| Type: mpar_test/msg/Alpha \\| Count: [1-9]")
elseif(TARGET mpar_bag_interop_tool)
  message(WARNING "node/npm not found: the MCAP interop test is not registered")
endif()

# mpar_msgs/TrackingStatus on the wire against the reference ROS 2 CDR stack (npm), both directions.
add_executable(tracking_status_cdr wire_interop/tracking_status_cdr.cpp)
target_link_libraries(tracking_status_cdr PRIVATE mpar::runtime mpar::defaults)
if(MPAR_NODE AND MPAR_NPM)
  add_test(NAME wire_interop_tracking_status
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/wire_interop/run.sh $<TARGET_FILE:tracking_status_cdr>)
  # Shares tests/mcap_interop/node_modules: never two npm installs at once.
  set_tests_properties(wire_interop_tracking_status PROPERTIES TIMEOUT 300 RESOURCE_LOCK mcap_interop_npm)
endif()

# Sources follow .clang-format and carry SPDX lines (tests/format/check_sources.sh).
find_program(MPAR_CLANG_FORMAT NAMES clang-format clang-format-14)
if(MPAR_CLANG_FORMAT)
  add_test(NAME source_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format/check_sources.sh ${MPAR_SOURCE_DIR}
                                      ${MPAR_CLANG_FORMAT})
  set_tests_properties(source_format PROPERTIES TIMEOUT 300)
else()
  message(WARNING "clang-format not found: the source_format test is not registered")
endif()

# Closed-loop planar MPAR on the simulated rig (composed bringup), accuracy against ground truth.
mpar_add_gtest(test_planar_closed_loop SOURCES planar_closed_loop/test_planar_closed_loop.cpp LIBS mpar::runtime TIMEOUT 900)
target_compile_definitions(test_planar_closed_loop PRIVATE MPAR_BRINGUP_DIR="${MPAR_SOURCE_DIR}/bringup")
add_dependencies(test_planar_closed_loop mpar_launch mpar_container mpar_sim_rig_component mpar_apriltag_detector
                 mpar_planar_pose mpar_projection_planar mpar_projector_output mpar_projection_evaluator)

if(MPAR_BUILD_BENCHMARKS)
  # Latency of the composed planar pipeline (not a test: prints a table).
  add_executable(mpar_planar_pipeline_bench benchmarks/planar_pipeline_bench.cpp)
  target_link_libraries(mpar_planar_pipeline_bench PRIVATE mpar::runtime mpar::node_common_sim mpar::bench_report mpar::defaults)
  target_compile_definitions(mpar_planar_pipeline_bench PRIVATE MPAR_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/benchmarks")
  # Latency of the composed corner pipeline (depth frame -> ICP -> rendered projector frame).
  add_executable(mpar_corner_pipeline_bench benchmarks/corner_pipeline_bench.cpp)
  target_link_libraries(mpar_corner_pipeline_bench PRIVATE mpar::runtime mpar::node_common_sim mpar::bench_report mpar::defaults)
  # Recording over DDS: a camera process at 30 Hz (image + cloud) into the recorder, drops counted.
  add_executable(mpar_record_bench benchmarks/record_bench.cpp)
  target_include_directories(mpar_record_bench PRIVATE ${MPAR_SOURCE_DIR}/components/bag/bench)
  target_link_libraries(mpar_record_bench PRIVATE mpar::runtime mpar::bag mpar::bench_report mpar::defaults)
  add_dependencies(mpar_record_bench mpar_bag_recorder)
  # Registered while moving (issue 15): photon-time table of bringup/sim_motion.launch.yaml in lock-step and real
  # time, and the real-time latency per stage (mpar_launch as a child process).
  add_executable(mpar_motion_bench benchmarks/motion_bench.cpp)
  target_link_libraries(mpar_motion_bench PRIVATE mpar::runtime mpar::bench_report yaml-cpp mpar::defaults)
  target_compile_definitions(mpar_motion_bench PRIVATE MPAR_BRINGUP_DIR="${MPAR_SOURCE_DIR}/bringup")
  add_dependencies(mpar_motion_bench mpar_launch mpar_container mpar_sim_rig_component mpar_apriltag_detector
                   mpar_planar_pose mpar_projection_planar mpar_projector_output mpar_projection_evaluator)
endif()

# Every shipped params/ file loads with the code that reads it.
mpar_add_gtest(test_shipped_params SOURCES params/test_shipped_params.cpp
  LIBS mpar::runtime mpar::sim_rig mpar::planar_pose_core mpar::projection_planar_core mpar::bim_model yaml-cpp opencv_imgcodecs)
target_compile_definitions(test_shipped_params PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                           MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
add_dependencies(test_shipped_params mpar_sim_rig_component mpar_apriltag_detector mpar_planar_pose
                 mpar_projection_planar mpar_projector_output mpar_projection_evaluator mpar_camera_capture_component
                 mpar_bag_recorder mpar_icp_tracker mpar_projection_render mpar_calibration
                 mpar_projection_check_node mpar_latency_calibration_node)

# Run-time parameter changes: live ones apply, the others are refused as read-only.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
mpar_add_gtest(test_parameter_changes SOURCES params/test_parameter_changes.cpp
  LIBS mpar::runtime mpar::planar_pose_core opencv_core opencv_imgcodecs)
target_compile_definitions(test_parameter_changes PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
add_dependencies(test_parameter_changes mpar_apriltag_detector mpar_projection_evaluator mpar_bag_recorder mpar_bag_player
  mpar_sim_rig_component mpar_camera_capture_component mpar_projector_output mpar_icp_tracker
  mpar_planar_pose mpar_projection_planar mpar_projection_render)

# Bad input to the running planar pipeline: clear errors, the pipeline keeps running.
mpar_add_gtest(test_pipeline_bad_input SOURCES planar_bad_input/test_pipeline_bad_input.cpp
  LIBS mpar::runtime mpar::node_common_sim opencv_imgproc)
target_compile_definitions(test_pipeline_bad_input PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                           MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
add_dependencies(test_pipeline_bad_input mpar_apriltag_detector mpar_planar_pose mpar_projection_planar)

# mpar_bag record / info / play / recover across processes.
mpar_add_gtest(test_bag_cli SOURCES bag_cli/test_bag_cli.cpp LIBS mpar::runtime mpar::bag TIMEOUT 300)
add_dependencies(test_bag_cli mpar_bag_cli mpar_bag_recorder mpar_bag_player)

# Player lock-step with a frame that times out: late answers never acknowledge later frames.
mpar_add_gtest(test_player_lockstep SOURCES recorded_topics/test_player_lockstep.cpp
  LIBS mpar::runtime mpar_bag_testing TIMEOUT 180)
add_dependencies(test_player_lockstep mpar_bag_player)

# Recorded topics (tests/data/*.mcap, see tests/data/README.md) replayed in lock-step into the pipeline.
mpar_add_gtest(test_planar_replay SOURCES recorded_topics/test_planar_replay.cpp
  LIBS mpar::runtime mpar::bag mpar::conversions opencv_core TIMEOUT 300)
target_compile_definitions(test_planar_replay PRIVATE MPAR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}" MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
add_dependencies(test_planar_replay mpar_bag_player mpar_apriltag_detector mpar_planar_pose mpar_projection_planar)
mpar_add_gtest(test_corner_replay SOURCES recorded_topics/test_corner_replay.cpp
  LIBS mpar::runtime mpar::bag mpar::conversions opencv_core TIMEOUT 300)
target_compile_definitions(test_corner_replay PRIVATE MPAR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}" MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
add_dependencies(test_corner_replay mpar_bag_player mpar_apriltag_detector mpar_planar_pose mpar_icp_tracker
                 mpar_projection_render)

# Closed-loop non-planar MPAR on the simulated corner (composed bringup): accuracy per plane,
# distance and angle against ground truth, and loss / re-initialisation.
mpar_add_gtest(test_corner_closed_loop SOURCES corner_closed_loop/test_corner_closed_loop.cpp LIBS mpar::runtime TIMEOUT 900)
target_compile_definitions(test_corner_closed_loop PRIVATE MPAR_BRINGUP_DIR="${MPAR_SOURCE_DIR}/bringup")
add_dependencies(test_corner_closed_loop mpar_launch mpar_container mpar_sim_rig_component mpar_apriltag_detector
                 mpar_planar_pose mpar_icp_tracker mpar_projection_render mpar_projector_output mpar_projection_evaluator)

# docs/qos.md row by row: each component subscription is reached by best-effort and reliable publishers.
mpar_add_gtest(test_subscription_qos SOURCES qos/test_subscription_qos.cpp LIBS mpar::runtime TIMEOUT 300)
target_compile_definitions(test_subscription_qos PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
  MPAR_SOURCE_DIR="${MPAR_SOURCE_DIR}" MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
add_dependencies(test_subscription_qos mpar_apriltag_detector mpar_planar_pose mpar_projection_planar mpar_projector_output
                 mpar_sim_rig_component mpar_projection_evaluator mpar_icp_tracker mpar_projection_render)
# The planar pipeline fed by a best-effort (sensor-data QoS) camera over DDS: a pose per frame.
mpar_add_gtest(test_best_effort_camera SOURCES qos/test_best_effort_camera.cpp
  LIBS mpar::runtime mpar::bag mpar::conversions opencv_core TIMEOUT 300)
target_compile_definitions(test_best_effort_camera PRIVATE MPAR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}" MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
add_dependencies(test_best_effort_camera mpar_apriltag_detector mpar_planar_pose)

# A downstream colcon package (tests/downstream) built against MPAR's install with
# find_package(mpar) and run against MPAR's rt_test_talker from that install. `colcon build`
# installs before `colcon test` runs, so the install prefix is in place when this test runs.
mpar_test_environment(downstream_env)
add_test(NAME downstream_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run_test.sh ${CMAKE_INSTALL_PREFIX}
                 ${CMAKE_CURRENT_BINARY_DIR}/downstream)
set_tests_properties(downstream_package PROPERTIES TIMEOUT 300 ENVIRONMENT "${downstream_env}")

# Rig calibration on the simulated rig (issue 13): the session driven by the sim's core in lock-step.
mpar_add_gtest(test_sim_calibration SOURCES calibration/test_sim_calibration.cpp
  LIBS mpar::calibration_core mpar::sim_rig mpar::node_common opencv_imgproc TIMEOUT 600)
target_compile_definitions(test_sim_calibration PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
# The same through topics: bringup/sim_calibrate.launch.yaml (calibrate, then check, then a bumped rig).
mpar_add_gtest(test_sim_calibrate_launch SOURCES calibration/test_sim_calibrate_launch.cpp
  LIBS mpar::runtime mpar::calibration_core mpar::sim_rig yaml-cpp TIMEOUT 900)
target_compile_definitions(test_sim_calibrate_launch PRIVATE MPAR_BRINGUP_DIR="${MPAR_SOURCE_DIR}/bringup"
                           MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
add_dependencies(test_sim_calibrate_launch mpar_launch mpar_container mpar_sim_rig_component mpar_calibration
                 mpar_calibrate sim_rig
                 mpar_apriltag_detector mpar_planar_pose mpar_projection_planar mpar_projector_output
                 mpar_projection_evaluator mpar_icp_tracker mpar_projection_render mpar_projection_check_node)

# Issue 14: the paper's experiments 3 and 4 measured by the rig's camera, and the closed-loop correction.
mpar_add_gtest(test_experiments SOURCES projection_check/test_experiments.cpp LIBS mpar::runtime TIMEOUT 900)
target_compile_definitions(test_experiments PRIVATE MPAR_BRINGUP_DIR="${MPAR_SOURCE_DIR}/bringup")
add_dependencies(test_experiments mpar_launch mpar_container mpar_sim_rig_component mpar_apriltag_detector
                 mpar_planar_pose mpar_projection_planar mpar_projector_output mpar_projection_evaluator
                 mpar_icp_tracker mpar_projection_render mpar_projection_check_node)

# Issue 15: registered while moving (the moving rig closed loop, with and without prediction).
mpar_add_gtest(test_sim_motion SOURCES motion/test_sim_motion.cpp LIBS mpar::runtime TIMEOUT 900)
target_compile_definitions(test_sim_motion PRIVATE MPAR_BRINGUP_DIR="${MPAR_SOURCE_DIR}/bringup")
add_dependencies(test_sim_motion mpar_launch mpar_container mpar_sim_rig_component mpar_apriltag_detector
                 mpar_planar_pose mpar_projection_planar mpar_projector_output mpar_projection_evaluator
                 mpar_icp_tracker mpar_projection_render)
mpar_add_gtest(test_prediction_node SOURCES motion/test_prediction_node.cpp
               LIBS mpar_projection_planar mpar::conversions mpar::runtime TIMEOUT 120)
target_compile_definitions(test_prediction_node PRIVATE MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
target_link_options(test_prediction_node PRIVATE -Wl,--no-as-needed)
