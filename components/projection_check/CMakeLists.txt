# SPDX-License-Identifier: Apache-2.0
# The camera measures what is projected (issue 14, section 1, planar case): planned verification
# dots and their projector image, their sub-pixel location in a camera frame, and their mapping to
# the surface through the physical tags' homography (H_w^c) with the error per mark.
# Core library target: mpar_projection_check_core (alias mpar::projection_check_core); no node yet.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(mpar_projection_check_core SHARED
  src/marks.cpp
  src/mark_detection.cpp
  src/world_mapping.cpp)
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
    LIBS mpar::projection_check_core mpar::testing_readme opencv_imgproc)
  target_compile_definitions(test_projection_check PRIVATE MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()
