# SPDX-License-Identifier: Apache-2.0
# projection_evaluator: projection error of the running pipeline against the simulator's truth.
# The core (no runtime, no messages): per-point errors, stamp matching, buckets, statistics, tables.
add_library(mpar_projection_evaluator_core SHARED
  src/buckets.cpp src/evaluation.cpp src/evaluator.cpp src/frame_matcher.cpp src/photon_evaluator.cpp
  src/run_settings.cpp src/statistics.cpp)
target_include_directories(mpar_projection_evaluator_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_projection_evaluator_core
  PUBLIC mpar::sim_rig mpar::params_core mpar::outcome_core PRIVATE mpar::defaults)
install(TARGETS mpar_projection_evaluator_core LIBRARY DESTINATION lib)

mpar_add_component(mpar_projection_evaluator CLASS mpar::projection_evaluator::ProjectionEvaluatorComponent
  EXECUTABLE projection_evaluator SOURCES src/projection_evaluator_component.cpp
  LIBS mpar_projection_evaluator_core mpar::projection_planar_core mpar::bim_model mpar::conversions mpar::node_common
       opencv_imgcodecs)

if(BUILD_TESTING)
  mpar_add_gtest(test_projection_evaluator
    SOURCES test/test_evaluation.cpp test/test_statistics.cpp test/test_buckets.cpp test/test_frame_matcher.cpp
            test/test_evaluator.cpp test/test_evaluator_parameters.cpp test/test_photon_evaluator.cpp
    LIBS mpar_projection_evaluator_core mpar::testing_readme)
  target_compile_definitions(test_projection_evaluator PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                             MPAR_COMPONENT_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")
  # The scoring on the shipped motion trajectories with the simulator core's true poses (no pipeline).
  mpar_add_gtest(test_photon_trajectories SOURCES test/test_photon_trajectories.cpp
    LIBS mpar_projection_evaluator_core mpar::projection_planar_core mpar::bim_model)
  target_compile_definitions(test_photon_trajectories PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}")
  # The node composed in-process, fed hand-made shown-frame and frame-timing messages.
  mpar_add_gtest(test_projection_evaluator_node SOURCES test/test_projection_evaluator_node.cpp
    LIBS mpar_projection_evaluator mpar_projection_evaluator_core mpar::conversions mpar::runtime)
  target_compile_definitions(test_projection_evaluator_node PRIVATE MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
  target_link_options(test_projection_evaluator_node PRIVATE -Wl,--no-as-needed)
endif()
