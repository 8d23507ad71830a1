# SPDX-License-Identifier: Apache-2.0
# Rig calibration on the real rig: a V4L2 camera (camera_capture), the projector as a full-screen
# window (projector_output) and the calibration node, which shows the Gray code patterns and
# captures a view whenever the board is in view, the rig is still and the view adds coverage
# (progress and what pose to try next in the log), then solves and writes the files into
# calibration_dir. For captures on a key press, run `mpar_calibrate --key` in a terminal (same
# namespace and parameters) next to bringup/robot_drivers.launch.yaml (README, "Calibrating your rig").
# mpar_launch bringup/robot_calibrate.launch.yaml [device:=/dev/video0] [calibration_dir:=DIR] [mode:=check]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/robot_calibrate.yaml}
  - arg: {name: device, default: /dev/video0}
  - arg: {name: calibration_dir, default: mpar_calibration, description: "where the files and the report are written (calibrate) or read (check)"}
  - arg: {name: mode, default: calibrate, description: "calibrate | check"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_robot_calibrate
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::camera_capture::CameraCaptureComponent
          name: camera_capture
          param: [{from: $(var params)}, {name: device, value: $(var device)}]
        - {pkg: mpar, plugin: mpar::projector_output::ProjectorOutputComponent, name: projector_output, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::calibration::CalibrationComponent
          name: calibration
          param: [{from: $(var params)}, {name: calibration_dir, value: $(var calibration_dir)}, {name: mode, value: $(var mode)}]
