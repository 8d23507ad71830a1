# Planar MPAR on the real rig, every component composed in one process (zero-copy): a V4L2 camera
# (camera_capture), AprilTag detection, planar pose, planar projection and the projector as a
# full-screen window.
# mpar_launch bringup/robot_planar.launch.yaml [ns:=/robot1] [device:=/dev/video2] [params:=FILE]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/robot_planar.yaml}
  - arg: {name: device, default: /dev/video0}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_robot_planar
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::camera_capture::CameraCaptureComponent
          name: camera_capture
          param: [{from: $(var params)}, {name: device, value: $(var device)}]
        - {pkg: mpar, plugin: mpar::apriltag::AprilTagDetectorComponent, name: apriltag_detector, param: [{from: $(var params)}]}
        - {pkg: mpar, plugin: mpar::planar_pose::PlanarPoseComponent, name: planar_pose, param: [{from: $(var params)}]}
        - {pkg: mpar, plugin: mpar::projection_planar::ProjectionPlanarComponent, name: projection_planar, param: [{from: $(var params)}]}
        - {pkg: mpar, plugin: mpar::projector_output::ProjectorOutputComponent, name: projector_output, param: [{from: $(var params)}]}
