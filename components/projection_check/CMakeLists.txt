# SPDX-License-Identifier: Apache-2.0
# The camera measures what is projected (issue 14, section 1, planar case): planned verification
# dots and their projector image, their sub-pixel location in a camera frame, and their mapping to
# the surface through the physical tags' homography (H_w^c) with the error per mark.
# Core library target: mpar_projection_check_core (alias mpar::projection_check_core); the node
# (projection_check) interleaves check frames with the content and measures them.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(mpar_projection_check_core SHARED
  src/marks.cpp
  src/mark_detection.cpp
  src/world_mapping.cpp
  src/surface_mapping.cpp
  src/projected_tag.cpp
  src/check_sequencer.cpp
  src/check_record.cpp
  src/check_settings.cpp
  src/check_measurement.cpp
  src/occlusion.cpp)
add_library(mpar::projection_check_core ALIAS mpar_projection_check_core)
target_include_directories(mpar_projection_check_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_projection_check_core
  PUBLIC opencv_core Eigen3::Eigen mpar::params_core mpar::outcome_core mpar::planar_pose_core
         mpar::apriltag_detector_core
  PRIVATE opencv_imgproc mpar::defaults)
install(TARGETS mpar_projection_check_core LIBRARY DESTINATION lib)

if(BUILD_TESTING)
  # Camera frames rendered by the test with OpenCV warps (not the simulator).
  mpar_add_gtest(test_projection_check
    SOURCES test/check_scene.cpp test/test_marks.cpp test/test_mark_detection.cpp test/test_world_mapping.cpp
            test/test_projection_check_parameters.cpp
            test/test_surface_mapping.cpp test/test_projected_tag.cpp test/test_check_sequencer.cpp test/test_check_record.cpp test/test_check_settings.cpp
            test/test_occlusion.cpp
    LIBS mpar::projection_check_core mpar::testing_readme opencv_imgproc)
  target_compile_definitions(test_projection_check PRIVATE MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md"
    MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()

if(MPAR_BUILD_BENCHMARKS)
  # The cost of one check frame (render the marks, find them, map them).
  add_executable(bench_projection_check bench/bench_projection_check.cpp test/check_scene.cpp)
  target_link_libraries(bench_projection_check PRIVATE mpar::projection_check_core mpar::testing opencv_imgproc
    mpar::bench_report mpar::defaults)
endif()

# The node: content frames in (the generator's), check frames interleaved, projector/image out;
# the camera frames that show the marks measured, projection_check/errors and a CSV out; the
# correction fed back (see README).
mpar_add_component(mpar_projection_check_node CLASS mpar::projection_check::ProjectionCheckComponent
  EXECUTABLE projection_check SOURCES src/node/projection_check_component.cpp
  LIBS mpar::projection_check_core mpar::projection_correction_core mpar::projection_report_core mpar::bim_model mpar::node_common
       mpar::conversions opencv_imgproc)
