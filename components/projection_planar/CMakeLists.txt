# SPDX-License-Identifier: Apache-2.0
# Planar projection generator core: content items, H_p^l = H_w^p H_l^w warp, fail-safe. No middleware.
# Core library target: mpar_projection_planar_core (alias mpar::projection_planar_core); the DDS component wraps it.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(mpar_projection_planar_core SHARED
  src/content_item.cpp
  src/content_loader.cpp
  src/fail_safe.cpp
  src/generator.cpp
  src/node_settings.cpp
  src/pattern.cpp
  src/photon_timing.cpp
  src/plane_frame.cpp
  src/warp.cpp)
add_library(mpar::projection_planar_core ALIAS mpar_projection_planar_core)
target_include_directories(mpar_projection_planar_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_projection_planar_core
  PUBLIC mpar::planar_pose_core mpar::params_core mpar::outcome_core Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs mpar::defaults)

if(BUILD_TESTING)
  mpar_add_gtest(test_projection_planar
    SOURCES test/test_content.cpp test/test_warp.cpp test/test_fail_safe.cpp test/test_projection_parameters.cpp
      test/test_photon_timing.cpp
    LIBS mpar::projection_planar_core mpar::testing_readme opencv_imgproc opencv_imgcodecs)
  target_compile_definitions(test_projection_planar PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                             MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()

if(MPAR_BUILD_BENCHMARKS AND TARGET mpar_apriltag_detector_core)
  # One table for the whole planar chain: detect (1280x720), pose (56 corners), warp (1920x1080).
  # Needs components/apriltag_detector added before this directory.
  add_executable(bench_planar_pipeline bench/bench_planar_pipeline.cpp)
  target_compile_definitions(bench_planar_pipeline PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
  target_link_libraries(bench_planar_pipeline PRIVATE mpar::projection_planar_core mpar::apriltag_detector_core mpar::testing
    opencv_imgproc mpar::bench_report mpar::defaults)
endif()

# The DDS node: pose/tracking -> projector/image (with the fail-safe). Its DDS side (fail-safe
# parameters, pose in, projector frames out, watchdog) is node_common's ProjectionNode, shared
# with projection_render.
mpar_add_component(mpar_projection_planar CLASS mpar::projection_planar::ProjectionPlanarComponent
  EXECUTABLE projection_planar SOURCES src/projection_planar_component.cpp
  LIBS mpar::node_common mpar::projection_planar_core)
