# SPDX-License-Identifier: Apache-2.0
# Planar pose core: tag map, camera_info, homography (paper eq. 2-5) and refined PnP. No middleware.
# Core library target: mpar_planar_pose_core (alias mpar::planar_pose_core); the DDS component wraps it.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)
find_package(yaml-cpp REQUIRED)

add_library(mpar_planar_pose_core SHARED
  src/camera_info.cpp
  src/camera_info_matcher.cpp
  src/distortion.cpp
  src/homography.cpp
  src/node_settings.cpp
  src/pose_estimator.cpp
  src/pose_settings.cpp
  src/refine_lm.cpp
  src/rig_extrinsics.cpp
  src/tag_map.cpp
  src/yaml_reader.cpp)
add_library(mpar::planar_pose_core ALIAS mpar_planar_pose_core)
target_include_directories(mpar_planar_pose_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_planar_pose_core
  PUBLIC Eigen3::Eigen yaml-cpp mpar::params_core mpar::outcome_core
  PRIVATE opencv_core opencv_calib3d mpar::defaults)

if(BUILD_TESTING)
mpar_add_gtest(test_planar_pose
  SOURCES test/test_camera_info.cpp test/test_tag_map.cpp test/test_homography.cpp
          test/test_pose_estimator.cpp test/test_robust_pose.cpp test/test_camera_info_matcher.cpp
          test/test_pose_parameters.cpp test/synthetic_view.cpp
  LIBS mpar::planar_pose_core mpar::testing_readme)
target_compile_definitions(test_planar_pose PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                           MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")

# Tags cut by the image border: OpenCV-drawn views through the AprilTag detector core.
mpar_add_gtest(test_planar_pose_border
  SOURCES test/test_border_tags.cpp test/tag_board_image.cpp test/synthetic_view.cpp
  LIBS mpar::planar_pose_core mpar::apriltag_detector_core opencv_imgproc)
target_compile_definitions(test_planar_pose_border PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()

if(MPAR_BUILD_BENCHMARKS)
  add_executable(bench_planar_pose bench/bench_pose.cpp test/synthetic_view.cpp)
  target_include_directories(bench_planar_pose PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_compile_definitions(bench_planar_pose PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
  target_link_libraries(bench_planar_pose PRIVATE mpar::planar_pose_core mpar::bench_report mpar::defaults)
endif()

# The DDS node: tags/detections -> pose/tracking, pose/camera, tf.
mpar_add_component(mpar_planar_pose CLASS mpar::planar_pose::PlanarPoseComponent EXECUTABLE planar_pose
  SOURCES src/planar_pose_component.cpp LIBS mpar::planar_pose_core mpar::node_common)
if(BUILD_TESTING)
  # The node composed in-process (projection_planar loaded by class name from the component
  # index, no link dependency): camera pose without the extrinsic, held detections, deadlines.
  mpar_add_gtest(test_planar_pose_node SOURCES test/test_planar_pose_node.cpp test/synthetic_view.cpp
    LIBS mpar_planar_pose mpar::planar_pose_core mpar::node_common mpar::runtime)
  target_compile_definitions(test_planar_pose_node PRIVATE MPAR_SOURCE_DIR="${MPAR_SOURCE_DIR}"
                             MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
  target_link_options(test_planar_pose_node PRIVATE -Wl,--no-as-needed)
endif()
