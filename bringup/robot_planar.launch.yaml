# Planar MPAR on the real rig, every component composed in one process (zero-copy): a V4L2 camera
# (camera_capture), AprilTag detection, planar pose, planar projection and the projector as a
# full-screen window; projection_check between the projection and the projector measures what is
# projected with the rig's camera (issue 14), by default only when asked:
#   publish a std_msgs/Header on <ns>/projection_check/trigger for one check, or start with
#   check_mode:=interleaved (a check every second) or check_mode:=dedicated (checks only, no content).
# The projection is drawn for the moment its light lands (issue 15): the pose is predicted from the
# vision poses fused with the robot's own odometry and IMU (its stack's odom, imu and tf_static
# base_link -> camera), over the display latency latency_calibration measured (latency_file);
# without odometry it predicts from vision alone, and goes dark when it cannot predict in bounds.
# mpar_launch bringup/robot_planar.launch.yaml [ns:=/robot1] [device:=/dev/video2] [params:=FILE]
#   [check_mode:=on_request|interleaved|dedicated] [check_dir:=mpar_check_output]
#   [prediction:=odometry|vision|off] [latency_file:=FILE] [odom_topic:=/odom] [imu_topic:=/imu]
#   [robot_tf_static:=/tf_static]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/robot_planar.yaml}
  - arg: {name: device, default: /dev/video0}
  - arg: {name: check_mode, default: on_request, description: "on_request | interleaved | dedicated"}
  - arg: {name: check_dir, default: mpar_check_output, description: "the check CSV and, when the run ends, its report"}
  - arg: {name: prediction, default: odometry, description: "odometry (vision + the robot's odom/imu) | vision | off"}
  - arg: {name: latency_file, default: "", description: "latency_calibration's YAML (publish_to_photon_s); empty: the params file's value"}
  - arg: {name: odom_topic, default: /odom, description: "the robot's nav_msgs/Odometry"}
  - arg: {name: imu_topic, default: /imu, description: "the robot's sensor_msgs/Imu (in base_link axes)"}
  - arg: {name: robot_tf_static, default: /tf_static, description: "where the robot publishes base_link -> camera"}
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
          param: [{from: $(var params)}, {name: prediction.mode, value: $(var prediction)}, {name: prediction.latency_file, value: $(var latency_file)}]
          remap:
            - {from: projector/image, to: projection/content}
            - {from: odom, to: $(var odom_topic)}
            - {from: imu, to: $(var imu_topic)}
            - {from: tf_static, to: $(var robot_tf_static)}
        - pkg: mpar
          plugin: mpar::projection_check::ProjectionCheckComponent
          name: projection_check
          param:
            - {from: $(var params)}
            - {name: schedule.mode, value: $(var check_mode)}
            - {name: csv_file, value: $(var check_dir)/projection_check.csv}
            - {name: report_dir, value: $(var check_dir)/report}
        - {pkg: mpar, plugin: mpar::projector_output::ProjectorOutputComponent, name: projector_output, param: [{from: $(var params)}]}
