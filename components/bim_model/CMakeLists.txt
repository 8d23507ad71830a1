# SPDX-License-Identifier: Apache-2.0
# mpar_bim_model: middleware-free core that loads as-built / as-planned BIM models (Assimp), places
# them in `world`, samples model point clouds for registration and reads the planned features
# (points, polylines) of a BIM parameter file. The DDS node and the tracker wrap it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED)

add_library(mpar_bim_model SHARED
  src/bim_model.cpp
  src/bim_model_file.cpp
  src/mesh_loader.cpp
  src/model_cloud.cpp
  src/strict_yaml.cpp
  src/surface_query.cpp)
add_library(mpar::bim_model ALIAS mpar_bim_model)
target_include_directories(mpar_bim_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mpar_bim_model
  PUBLIC mpar::renderer mpar::params_core Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp assimp::assimp mpar::defaults)

# Generator of the shipped as-planned model of the corner scene (params/bim/, params/bim_corner.yaml)
# from params/scene_corner.yaml; the library part is shared with the test that keeps them in sync.
add_library(mpar_bim_corner_generator STATIC tools/corner_generator.cpp)
target_include_directories(mpar_bim_corner_generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools
                                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mpar_bim_corner_generator
  PUBLIC mpar::bim_model opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs yaml-cpp mpar::defaults)
add_executable(make_corner_bim tools/make_corner_bim.cpp)
target_link_libraries(make_corner_bim PRIVATE mpar_bim_corner_generator mpar::defaults)
target_compile_definitions(make_corner_bim PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")

if(BUILD_TESTING)
  mpar_add_gtest(test_bim_model
    SOURCES test/test_mesh_loader.cpp test/test_model_cloud.cpp test/test_bim_model_file.cpp
            test/test_bim_model_parameters.cpp
    LIBS mpar::bim_model mpar::testing_readme opencv_imgcodecs opencv_imgproc)
  target_compile_definitions(test_bim_model PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                             MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
  # The shipped corner model against the simulated scene it describes (sim_rig reads the scene).
  mpar_add_gtest(test_bim_corner
    SOURCES test/test_bim_corner.cpp
    LIBS mpar::bim_model mpar_bim_corner_generator mpar::sim_rig opencv_imgcodecs)
  target_compile_definitions(test_bim_corner PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()

if(MPAR_BUILD_BENCHMARKS)
  add_executable(bench_bim_model bench/bench_bim_model.cpp)
  target_link_libraries(bench_bim_model PRIVATE mpar::bim_model mpar::bench_report mpar::defaults)
  target_compile_definitions(bench_bim_model PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()
