# SPDX-License-Identifier: Apache-2.0
# mpar_sim_rig: middleware-free core of the simulated camera–projector–depth rig (scene and rig
# files, ray-cast ground truth, trajectories, noise, closed-loop rendering). The DDS node wraps it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(apriltag REQUIRED)
find_package(assimp REQUIRED)

add_library(mpar_sim_rig SHARED
  src/node_settings.cpp
  src/motion_sensors.cpp
  src/noise.cpp
  src/ray_caster.cpp
  src/rig.cpp
  src/rig_loader.cpp
  src/scene.cpp
  src/scene_loader.cpp
  src/scene_meshes.cpp
  src/sim_rig.cpp
  src/tag_family.cpp
  src/timing.cpp
  src/trajectory.cpp
  src/yaml_params.cpp)
add_library(mpar::sim_rig ALIAS mpar_sim_rig)
target_include_directories(mpar_sim_rig PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mpar_sim_rig
  PUBLIC mpar::renderer mpar::params_core Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc yaml-cpp apriltag::apriltag assimp::assimp mpar::defaults)

if(BUILD_TESTING)
  # test_sim_rig_calibrate.cpp decodes the simulator's Gray code frames with calibration_core.
  mpar_add_gtest(test_sim_rig
    SOURCES test/test_scene_files.cpp test/test_rig_files.cpp test/test_ray_caster.cpp test/test_trajectory.cpp
            test/test_motion_sensors.cpp test/test_apriltag_view.cpp test/test_sim_rig.cpp test/test_sim_rig_parameters.cpp
            test/test_sim_rig_calibrate.cpp test/test_timing.cpp
    LIBS mpar::sim_rig mpar::testing_readme apriltag::apriltag opencv_imgproc opencv_calib3d yaml-cpp
         mpar::calibration_core)
  target_compile_definitions(test_sim_rig PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                                                  MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
endif()

if(MPAR_BUILD_BENCHMARKS)
  add_executable(bench_sim_rig bench/bench_sim_rig.cpp)
  target_link_libraries(bench_sim_rig PRIVATE mpar::sim_rig opencv_imgproc mpar::bench_report mpar::defaults)
  target_compile_definitions(bench_sim_rig PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
  # Cost of the exposure model (ms per step at 1, 3, 5 samples): the figures in the README.
  add_executable(bench_sim_rig_exposure bench/bench_sim_rig_exposure.cpp)
  target_link_libraries(bench_sim_rig_exposure PRIVATE mpar::sim_rig opencv_imgproc mpar::defaults)
  target_compile_definitions(bench_sim_rig_exposure PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
endif()

# The DDS node over the core: same topics as a hardware rig.
mpar_add_component(mpar_sim_rig_component CLASS mpar::sim_rig::SimRigComponent EXECUTABLE sim_rig
  SOURCES src/sim_rig_component.cpp LIBS mpar::sim_rig mpar::node_common mpar::node_common_sim opencv_imgproc)

if(BUILD_TESTING)
  # The node in-process with a listener: live rate changes, refused restart-only changes.
  mpar_add_gtest(test_sim_rig_node SOURCES test/test_sim_rig_node.cpp
    LIBS mpar_sim_rig_component mpar::runtime)
  target_compile_definitions(test_sim_rig_node PRIVATE MPAR_SOURCE_DIR="${MPAR_SOURCE_DIR}")
  # The component registers itself when its library loads; keep it linked although the test
  # names none of its symbols.
  target_link_options(test_sim_rig_node PRIVATE -Wl,--no-as-needed)
endif()
