# Planar MPAR on the real rig, every component composed in one process (zero-copy): a V4L2 camera
# (camera_capture), AprilTag detection, planar pose, planar projection and the projector as a
# full-screen window; projection_check between the projection and the projector measures what is
# projected with the rig's camera (issue 14), by default only when asked:
#   publish a std_msgs/Header on <ns>/projection_check/trigger for one check, or start with
#   check_mode:=interleaved (a check every second) or check_mode:=dedicated (checks only, no content).
# mpar_launch bringup/robot_planar.launch.yaml [ns:=/robot1] [device:=/dev/video2] [params:=FILE]
#   [check_mode:=on_request|interleaved|dedicated] [check_dir:=mpar_check_output]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/robot_planar.yaml}
  - arg: {name: device, default: /dev/video0}
  - arg: {name: check_mode, default: on_request, description: "on_request | interleaved | dedicated"}
  - arg: {name: check_dir, default: mpar_check_output, description: "the check CSV and, when the run ends, its report"}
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
        - pkg: mpar
          plugin: mpar::projection_planar::ProjectionPlanarComponent
          name: projection_planar
          param: [{from: $(var params)}]
          remap: [{from: projector/image, to: projection/content}]
        - pkg: mpar
          plugin: mpar::projection_check::ProjectionCheckComponent
          name: projection_check
          param:
            - {from: $(var params)}
            - {name: schedule.mode, value: $(var check_mode)}
            - {name: csv_file, value: $(var check_dir)/projection_check.csv}
            - {name: report_dir, value: $(var check_dir)/report}
        - {pkg: mpar, plugin: mpar::projector_output::ProjectorOutputComponent, name: projector_output, param: [{from: $(var params)}]}
