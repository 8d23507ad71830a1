# SPDX-License-Identifier: Apache-2.0
# Pose prediction (issue 15): the camera pose at the photon time of a projector frame, from late
# vision poses fused with odometry and IMU (delayed-state EKF) or vision alone (constant velocity).
# Core library target: mpar_pose_prediction_core (alias mpar::pose_prediction_core); the node
# side (subscriptions, tf, the projector's photon time) is written by the components that use it.
find_package(Eigen3 REQUIRED NO_MODULE)

add_library(mpar_pose_prediction_core SHARED
  src/geometry.cpp
  src/pose_predictor.cpp
  src/settings.cpp)
add_library(mpar::pose_prediction_core ALIAS mpar_pose_prediction_core)
target_include_directories(mpar_pose_prediction_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_pose_prediction_core
  PUBLIC Eigen3::Eigen mpar::params_core mpar::outcome_core
  PRIVATE mpar::defaults)
install(TARGETS mpar_pose_prediction_core LIBRARY DESTINATION lib)

if(BUILD_TESTING)
  mpar_add_gtest(test_pose_prediction
    SOURCES test/motion.cpp test/test_pose_predictor.cpp test/test_predictor_inputs.cpp
            test/test_predictor_parameters.cpp
    LIBS mpar::pose_prediction_core mpar::testing_readme)
  target_compile_definitions(test_pose_prediction PRIVATE MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()

if(MPAR_BUILD_BENCHMARKS)
  # predict() cost and the accuracy sweep of the tuning knobs on the tests' known motions.
  add_executable(bench_pose_prediction bench/bench_pose_prediction.cpp test/motion.cpp)
  target_link_libraries(bench_pose_prediction PRIVATE mpar::pose_prediction_core mpar::bench_report mpar::defaults)
endif()
