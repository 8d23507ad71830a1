# SPDX-License-Identifier: Apache-2.0
# Rig calibration by structured light (issue 13), first piece: the middleware-free core with the
# Gray code patterns, their decoder and local homographies (Moreno & Taubin 2012); second piece: the
# rig solver (per-device cv::calibrateCamera, then a joint Levenberg-Marquardt refinement) and the
# atomic writers of the calibration files (planar_pose_core's CameraInfo and loaders, a core).
# Core library target: mpar_calibration_core (alias mpar::calibration_core).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d imgcodecs)

add_library(mpar_calibration_core SHARED
  src/gray_code.cpp
  src/gray_code_decoder.cpp
  src/local_homography.cpp
  src/rig_solver.cpp
  src/calibration_files.cpp
  src/board.cpp
  src/calibration_view.cpp
  src/calibration_check.cpp
  src/coverage.cpp
  src/calibration_report.cpp
  src/pattern_sequencer.cpp
  src/calibration_run_settings.cpp
  src/calibration_session.cpp)
add_library(mpar::calibration_core ALIAS mpar_calibration_core)
target_include_directories(mpar_calibration_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_calibration_core
  PUBLIC opencv_core Eigen3::Eigen mpar::params_core mpar::outcome_core mpar::planar_pose_core
         mpar::apriltag_detector_core
  PRIVATE opencv_imgproc opencv_calib3d opencv_imgcodecs mpar::defaults)
install(TARGETS mpar_calibration_core LIBRARY DESTINATION lib)

if(BUILD_TESTING)
  # Rendered camera frames (OpenCV warps, not the simulator): gamma, ambient, blur, noise.
  mpar_add_gtest(test_calibration
    SOURCES test/test_gray_code.cpp test/test_local_homography.cpp test/test_calibration_parameters.cpp
            test/structured_light_scene.cpp test/test_rig_solver.cpp test/test_calibration_files.cpp
            test/test_board.cpp test/test_calibration_view.cpp test/test_calibration_check.cpp
            test/test_coverage.cpp test/test_calibration_report.cpp test/test_pattern_sequencer.cpp test/test_calibration_run.cpp
    LIBS mpar::calibration_core mpar::testing_readme opencv_imgproc opencv_imgcodecs opencv_calib3d yaml-cpp)
  # The solver test takes the shipped calibration (params/calibration) as the truth it must recover.
  target_compile_definitions(test_calibration PRIVATE MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md"
    MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()

# The node (a component, also loadable in mpar_container) and the mpar_calibrate command.
mpar_add_component(mpar_calibration CLASS mpar::calibration::CalibrationComponent EXECUTABLE calibration
  SOURCES src/node/calibration_component.cpp
  LIBS mpar::calibration_core mpar::node_common mpar::conversions opencv_imgproc)
add_executable(mpar_calibrate tools/mpar_calibrate_main.cpp)
target_link_libraries(mpar_calibrate PRIVATE mpar_calibration mpar::runtime mpar::defaults)
install(TARGETS mpar_calibrate RUNTIME DESTINATION bin)
