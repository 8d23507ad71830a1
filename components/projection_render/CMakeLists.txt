# SPDX-License-Identifier: Apache-2.0
# Non-planar projection generator core (paper §3.2.2, §4.2.2): textured model render from the
# projector pose with K_p, and the eq. 1 line pattern with depth-tested occlusion, behind the
# planar generator's fail-safe. No middleware; the DDS node at the end wraps it.
# Core library target: mpar_projection_render_core (alias mpar::projection_render_core).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(mpar_projection_render_core SHARED
  src/frustum.cpp
  src/generator.cpp
  src/line_pattern.cpp
  src/settings.cpp)
add_library(mpar::projection_render_core ALIAS mpar_projection_render_core)
target_include_directories(mpar_projection_render_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_projection_render_core
  PUBLIC mpar::renderer mpar::projection_planar_core mpar::params_core mpar::outcome_core Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc mpar::defaults)

if(BUILD_TESTING)
  mpar_add_gtest(test_projection_render
    SOURCES test/test_line_pattern.cpp test/test_textured.cpp test/test_sim_ground_truth.cpp
            test/test_fail_safe_and_input.cpp test/test_render_parameters.cpp
    LIBS mpar::projection_render_core mpar::sim_rig mpar::testing_readme opencv_imgproc opencv_calib3d)
  target_compile_definitions(test_projection_render PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                             MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()

if(MPAR_BUILD_BENCHMARKS)
  add_executable(bench_projection_render bench/bench_projection_render.cpp)
  target_link_libraries(bench_projection_render PRIVATE mpar::projection_render_core mpar::sim_rig mpar::bench_report mpar::defaults)
  target_compile_definitions(bench_projection_render PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()

# The DDS node: pose/tracking -> projector/image of the rendered BIM model (with the fail-safe).
mpar_add_component(mpar_projection_render CLASS mpar::projection_render::ProjectionRenderComponent
  EXECUTABLE projection_render SOURCES src/nodes/projection_render_component.cpp
  LIBS mpar::node_common mpar::projection_render_core mpar::bim_model)
