# SPDX-License-Identifier: Apache-2.0
# Latency calibration on the simulated rig: the sim steps in lock-step with the latency_calibration
# node, which answers every camera frame with a dark or bright projector frame, flips the level
# after dithered holds, times when each change appears in the camera frames, logs the publish ->
# photon latency and writes it as YAML (output_file), then exits.
# mpar_launch bringup/sim_latency.launch.yaml [output_file:=mpar_latency_calibration.yaml] [flips:=40]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_latency.yaml}
  - arg: {name: output_file, default: mpar_latency_calibration.yaml, description: "where the result YAML is written"}
  - arg: {name: flips, default: "40", description: "measured flips"}
  - arg: {name: rig_file, default: params/sim_rig_calibrate.yaml, description: "the simulated rig (still poses)"}
  - arg: {name: overrides, default: $(var params), description: "a second parameter file on top of params (e.g. params/sim_motion_latency.yaml)"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_sim_latency
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::sim_rig::SimRigComponent
          name: sim_rig
          param: [{from: $(var params)}, {from: $(var overrides)}, {name: rig_file, value: $(var rig_file)}]
        - pkg: mpar
          plugin: mpar::latency_calibration::LatencyCalibrationComponent
          name: latency_calibration
          param: [{from: $(var params)}, {from: $(var overrides)}, {name: output_file, value: $(var output_file)}, {name: flips, value: $(var flips)}]
