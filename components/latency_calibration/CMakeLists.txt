# SPDX-License-Identifier: Apache-2.0
# Latency calibration (issue 15): the projector flips between dark and bright, the camera times when
# each change appears, and the publish -> first photon latency (refresh quantisation included) follows.
# Core library target: mpar_latency_calibration_core (alias mpar::latency_calibration_core); the node
# (latency_calibration) drives projector/image from camera/image_raw and writes the result YAML.
find_package(OpenCV REQUIRED COMPONENTS core)

add_library(mpar_latency_calibration_core SHARED
  src/latency_settings.cpp
  src/latency_calibration.cpp)
add_library(mpar::latency_calibration_core ALIAS mpar_latency_calibration_core)
target_include_directories(mpar_latency_calibration_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_latency_calibration_core
  PUBLIC opencv_core mpar::params_core mpar::outcome_core
  PRIVATE mpar::defaults)
install(TARGETS mpar_latency_calibration_core LIBRARY DESTINATION lib)

if(BUILD_TESTING)
  # Against a synthetic exposure model written in the test (not the simulator).
  mpar_add_gtest(test_latency_calibration
    SOURCES test/exposure_model.cpp test/test_latency_estimator.cpp test/test_flip_sequencer.cpp
            test/test_latency_parameters.cpp
    LIBS mpar::latency_calibration_core mpar::testing_readme)
  target_compile_definitions(test_latency_calibration PRIVATE
    MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()

# The node; the result file is written by calibration's atomic writer (temp, fsync, rename, .bak).
mpar_add_component(mpar_latency_calibration_node CLASS mpar::latency_calibration::LatencyCalibrationComponent
  EXECUTABLE latency_calibration SOURCES src/node/latency_calibration_component.cpp
  LIBS mpar::latency_calibration_core mpar::calibration_core mpar::node_common mpar::conversions)

if(BUILD_TESTING)
  # The node composed in-process with a camera-projector model of the test's own, in real time.
  mpar_add_gtest(test_latency_calibration_node SOURCES test/test_latency_calibration_node.cpp
    LIBS mpar_latency_calibration_node mpar::latency_calibration_core mpar::node_common mpar::conversions mpar::runtime
    TIMEOUT 120)
endif()
