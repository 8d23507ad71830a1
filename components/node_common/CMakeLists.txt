# SPDX-License-Identifier: Apache-2.0
# mpar_node_common: the node side that several component nodes share (message conversions of core
# types, the tracker outputs, the projection generator node base). It links the runtime and the
# generated messages so that no *_core library has to; see README.md for the rule.
find_package(OpenCV REQUIRED COMPONENTS core)

add_library(mpar_node_common SHARED src/limited_log.cpp src/pose_prediction_input.cpp src/projection_node.cpp src/settings_parameters.cpp)
add_library(mpar::node_common ALIAS mpar_node_common)
target_include_directories(mpar_node_common PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(mpar_node_common
  PUBLIC mpar::runtime mpar::params_core mpar::outcome_core mpar::conversions mpar::planar_pose_core mpar::projection_planar_core
         mpar::pose_prediction_core opencv_core
  PRIVATE mpar::defaults)

# The simulator's calibration as messages (header-only, include/mpar/node_common/sim_calibration_msgs.hpp):
# for the sim_rig node and the pipeline tests and benchmarks. A separate target so that the
# product's nodes do not link the simulator.
add_library(mpar_node_common_sim INTERFACE)
add_library(mpar::node_common_sim ALIAS mpar_node_common_sim)
target_link_libraries(mpar_node_common_sim INTERFACE mpar::node_common mpar::sim_rig)
