# SPDX-License-Identifier: Apache-2.0
# projector_output: the projector is a display; frames go to a full-screen window, files or nowhere.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs highgui)
add_library(mpar_projector_output_core SHARED src/frame_sink.cpp src/window_sink.cpp)
target_include_directories(mpar_projector_output_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_projector_output_core
  PUBLIC opencv_core mpar::params_core mpar::outcome_core
  PRIVATE opencv_imgcodecs opencv_highgui mpar::defaults)
install(TARGETS mpar_projector_output_core LIBRARY DESTINATION lib)

mpar_add_component(mpar_projector_output CLASS mpar::projector_output::ProjectorOutputComponent
  EXECUTABLE projector_output SOURCES src/projector_output_component.cpp
  LIBS mpar_projector_output_core mpar::conversions mpar::node_common)

if(BUILD_TESTING)
  mpar_add_gtest(test_projector_output SOURCES test/test_frame_sink.cpp test/test_sink_parameters.cpp
    LIBS mpar_projector_output_core mpar::testing_readme opencv_imgcodecs)
  target_compile_definitions(test_projector_output PRIVATE MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")

  # The window sink on a virtual screen (Xvfb + openbox), next to the renderer in one process.
  find_package(X11 REQUIRED)
  mpar_add_gtest(test_window_sink_xvfb SOURCES test/test_window_sink_xvfb.cpp
    LIBS mpar_projector_output_core mpar::renderer opencv_imgproc X11::X11 TIMEOUT 120)
endif()
