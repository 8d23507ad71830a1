# SPDX-License-Identifier: Apache-2.0
# Rig calibration on the simulated rig, end to end: the sim moves the rig through the pose set of
# the rig file and steps in lock-step with the calibration node, which shows the Gray code patterns
# on projector/image, captures a view at each still pose, solves and writes camera.yaml,
# projector.yaml, camera_projector_extrinsics.yaml and report/ into calibration_dir, then exits.
# mpar_launch bringup/sim_calibrate.launch.yaml [calibration_dir:=mpar_calibration] [mode:=check]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_calibrate.yaml}
  - arg: {name: calibration_dir, default: mpar_calibration, description: "where the files and the report are written (calibrate) or read (check)"}
  - arg: {name: mode, default: calibrate, description: "calibrate | check"}
  - arg: {name: rig_file, default: params/sim_rig_calibrate.yaml, description: "the simulated rig and its pose set"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_sim_calibrate
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::sim_rig::SimRigComponent
          name: sim_rig
          param: [{from: $(var params)}, {name: rig_file, value: $(var rig_file)}]
        - pkg: mpar
          plugin: mpar::calibration::CalibrationComponent
          name: calibration
          param: [{from: $(var params)}, {name: calibration_dir, value: $(var calibration_dir)}, {name: mode, value: $(var mode)}]
