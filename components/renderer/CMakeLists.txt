# SPDX-License-Identifier: Apache-2.0
# mpar_renderer: offscreen OpenGL (OSMesa, GL 4.5 core) renderer in the OpenCV camera convention.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Eigen3 REQUIRED)

add_library(mpar_renderer SHARED
  src/camera_model.cpp
  src/gl_api.cpp
  src/mesh.cpp
  src/osmesa_context.cpp
  src/renderer.cpp)
add_library(mpar::renderer ALIAS mpar_renderer)
target_include_directories(mpar_renderer PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mpar_renderer
  PUBLIC Eigen3::Eigen opencv_core mpar::params_core
  PRIVATE PkgConfig::OSMESA mpar::defaults)

if(BUILD_TESTING)
  mpar_add_gtest(test_renderer
    SOURCES test/test_camera_model.cpp test/test_render_geometry.cpp test/test_projective_texture.cpp
            test/test_renderer_parameters.cpp
    LIBS mpar::renderer mpar::testing_readme opencv_imgproc)
  target_compile_definitions(test_renderer PRIVATE MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()

if(MPAR_BUILD_BENCHMARKS)
  add_executable(bench_renderer bench/bench_renderer.cpp)
  target_link_libraries(bench_renderer PRIVATE mpar::renderer mpar::bench_report mpar::defaults)
endif()
