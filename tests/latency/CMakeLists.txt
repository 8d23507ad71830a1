# SPDX-License-Identifier: Apache-2.0
# Latency calibration end to end on the simulated rig (issue 15): the sim node in lock-step with its
# time model (exposure, transfer, refresh, display lag, processing delay) and the latency_calibration
# node, composed in-process; the recovered latency against the one the sim models.
mpar_add_gtest(test_sim_latency SOURCES test_sim_latency.cpp
  LIBS mpar_latency_calibration_node mpar::latency_calibration_core mpar::node_common mpar::runtime TIMEOUT 600)
target_compile_definitions(test_sim_latency PRIVATE MPAR_PARAMS_DIR="${MPAR_PARAMS_DIR}"
                           MPAR_SHARE_DIR="${CMAKE_BINARY_DIR}/share/mpar")
add_dependencies(test_sim_latency mpar_sim_rig_component)
