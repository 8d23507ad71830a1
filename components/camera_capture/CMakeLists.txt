# SPDX-License-Identifier: Apache-2.0
# camera_capture: frames from a real camera (OpenCV VideoCapture over V4L2), a video file or an
# image sequence, published as camera/image_raw + camera/camera_info with the calibration from a
# ROS camera_info YAML. Core library mpar_camera_capture_core (no middleware) + the thin node.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

add_library(mpar_camera_capture_core SHARED
  src/capture_settings.cpp
  src/frame_source.cpp
  src/image_sequence_source.cpp
  src/video_capture_source.cpp)
add_library(mpar::camera_capture_core ALIAS mpar_camera_capture_core)
target_include_directories(mpar_camera_capture_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_camera_capture_core
  PUBLIC opencv_core mpar::params_core mpar::outcome_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio mpar::defaults)

# The DDS node: frames from the core -> camera/image_raw, camera/camera_info.
mpar_add_component(mpar_camera_capture_component CLASS mpar::camera_capture::CameraCaptureComponent
  EXECUTABLE camera_capture
  SOURCES src/camera_capture_component.cpp
  LIBS mpar::camera_capture_core mpar::planar_pose_core mpar::conversions mpar::node_common)

if(BUILD_TESTING)
  # Core: sources and settings, no middleware.
  mpar_add_gtest(test_camera_capture
    SOURCES test/test_frame_sources.cpp test/test_capture_settings.cpp test/test_support.cpp
    LIBS mpar::camera_capture_core mpar::testing_readme opencv_imgcodecs opencv_videoio)
  target_compile_definitions(test_camera_capture PRIVATE MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
  # Node: the component composed in-process next to a subscriber; params/robot_planar.yaml.
  mpar_add_gtest(test_camera_capture_node
    SOURCES test/test_camera_capture_node.cpp test/test_support.cpp
            # The launcher's own parser, to check bringup/robot_planar.launch.yaml as mpar_launch reads it.
            ${MPAR_RUNTIME_DIR}/src/launch/launch_file.cpp
    LIBS mpar_camera_capture_component mpar::camera_capture_core mpar::planar_pose_core mpar::conversions mpar::runtime
         opencv_imgcodecs yaml-cpp)
  target_include_directories(test_camera_capture_node PRIVATE ${MPAR_RUNTIME_DIR}/src)
  target_compile_definitions(test_camera_capture_node PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                                                               MPAR_SOURCE_DIR="${MPAR_SOURCE_DIR}")
  # The component registers itself when its library loads; keep it linked although the test
  # names none of its symbols.
  target_link_options(test_camera_capture_node PRIVATE -Wl,--no-as-needed)
endif()
