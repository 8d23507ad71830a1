# SPDX-License-Identifier: Apache-2.0
# AprilTag detector core: libapriltag on cv::Mat, no middleware.
# Core library target: mpar_apriltag_detector_core (alias mpar::apriltag_detector_core); the DDS component wraps it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(apriltag REQUIRED)

add_library(mpar_apriltag_detector_core SHARED
  src/adaptive_decimation.cpp
  src/detector.cpp
  src/family.cpp
  src/overlay.cpp
  src/settings.cpp
  src/tag_image.cpp
  src/tag_predictor.cpp)
add_library(mpar::apriltag_detector_core ALIAS mpar_apriltag_detector_core)
target_include_directories(mpar_apriltag_detector_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_apriltag_detector_core
  PUBLIC opencv_core mpar::params_core mpar::outcome_core
  PRIVATE opencv_imgproc apriltag::apriltag mpar::defaults)

if(BUILD_TESTING)
mpar_add_gtest(test_apriltag_detector
  SOURCES test/test_detector.cpp test/test_tag_image.cpp
          test/test_real_photos.cpp test/photo_reference.cpp test/test_adaptive_decimation.cpp
          test/test_detector_parameters.cpp test/test_windowed_detection.cpp
  LIBS mpar::apriltag_detector_core mpar::testing mpar::testing_readme opencv_imgproc opencv_imgcodecs)
target_compile_definitions(test_apriltag_detector PRIVATE MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
# Real photographs with reference corners (test/data/README.md: origin and licence).
target_compile_definitions(test_apriltag_detector PRIVATE MPAR_APRILTAG_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
endif()

if(MPAR_BUILD_BENCHMARKS)
  add_executable(bench_apriltag_detector bench/bench_detector.cpp)
  target_link_libraries(bench_apriltag_detector PRIVATE mpar::apriltag_detector_core mpar::testing opencv_imgproc mpar::bench_report mpar::defaults)
  # Settings sweep on the real photographs and the simulator's views; writes JSON.
  add_executable(bench_apriltag_detector_sweep bench/bench_detector_sweep.cpp test/photo_reference.cpp)
  target_include_directories(bench_apriltag_detector_sweep PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(bench_apriltag_detector_sweep PRIVATE mpar::apriltag_detector_core mpar::sim_rig
    apriltag::apriltag opencv_imgproc opencv_imgcodecs mpar::bench_report mpar::defaults)
  target_compile_definitions(bench_apriltag_detector_sweep PRIVATE
    MPAR_APRILTAG_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data" MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()

# The DDS node: camera/image_raw -> tags/detections (+ tags/overlay while subscribed).
mpar_add_component(mpar_apriltag_detector CLASS mpar::apriltag::AprilTagDetectorComponent EXECUTABLE apriltag_detector
  SOURCES src/apriltag_detector_component.cpp LIBS mpar::apriltag_detector_core mpar::conversions mpar::node_common)
