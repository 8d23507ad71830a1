# SPDX-License-Identifier: Apache-2.0
# The real rig's drivers alone: a V4L2 camera (camera_capture) and the projector as a full-screen
# window (projector_output), for a command that drives them from a terminal, e.g.
#   mpar_calibrate --key --dir my_rig --ros-args --params-file install/mpar/share/mpar/params/robot_calibrate.yaml
# mpar_launch bringup/robot_drivers.launch.yaml [device:=/dev/video0] [ns:=/mpar]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/robot_calibrate.yaml}
  - arg: {name: device, default: /dev/video0}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_robot_drivers
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::camera_capture::CameraCaptureComponent
          name: camera_capture
          param: [{from: $(var params)}, {name: device, value: $(var device)}]
        - {pkg: mpar, plugin: mpar::projector_output::ProjectorOutputComponent, name: projector_output, param: [{from: $(var params)}]}
