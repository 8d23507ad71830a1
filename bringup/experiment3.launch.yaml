# The paper's experiment 3 measured by the rig's own camera (issue 14): the planar pipeline on the
# simulated rig sweeping 90-140 cm x -40..+40 deg, with projection_check between the projection and
# the projector. Each check is a dark reference frame, then the marks (14 dots and the projected
# AprilTag's 4 corners), found in the camera frame, mapped to the wall through the physical tags'
# homography (the paper's H_w^c) and written with the simulator's truth beside them; the report
# (HTML, SVG figures, summary) is written when the run ends.
#   mpar_launch bringup/experiment3.launch.yaml [rig_file:=params/sim_rig_experiment3_given.yaml]
#     [calibration_dir:=DIR] [correction:=true] [run_label:=given] [output_dir:=experiment3_output] [frames:=324]
#     [check_mode:=dedicated|interleaved|on_request] [check_period:=30]
# The default rig file tells the pipeline the simulator's true calibration; the _given one a
# calibration off by 1 % projector focal length, 2 mm and 0.3 deg; calibration_dir: what
# mpar_calibrate estimated. correction:=true feeds the marks back into the projector calibration.
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/experiment3.yaml}
  - arg: {name: frames, default: "324"}
  - arg: {name: output_dir, default: experiment3_output}
  - arg: {name: rig_file, default: params/sim_rig_experiment3.yaml, description: "the simulated rig and the calibration it tells the pipeline"}
  - arg: {name: calibration_dir, default: "", description: "folder of mpar_calibrate's files the pipeline is told instead"}
  - arg: {name: correction, default: "false", description: "true: the camera-measured marks correct the projector calibration"}
  - arg: {name: check_mode, default: dedicated, description: "dedicated (checks only) | interleaved (a check after every check_period content frames) | on_request"}
  - arg: {name: check_period, default: "30", description: "content frames between two checks (interleaved)"}
  - arg: {name: run_label, default: true_calibration, description: "the CSV run column (true_calibration, given, given+correction, estimated; a YAML bool or number is refused)"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_experiment3
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::sim_rig::SimRigComponent
          name: sim_rig
          param: [{from: $(var params)}, {name: rig_file, value: $(var rig_file)}, {name: given_calibration_dir, value: $(var calibration_dir)}]
        - {pkg: mpar, plugin: mpar::apriltag::AprilTagDetectorComponent, name: apriltag_detector, param: [{from: $(var params)}]}
        # The pose nodes take T_camera_projector from projection_check (the calibration in force).
        - pkg: mpar
          plugin: mpar::planar_pose::PlanarPoseComponent
          name: planar_pose
          param: [{from: $(var params)}]
          remap: [{from: tf_static, to: correction/tf_static}]
        - pkg: mpar
          plugin: mpar::planar_pose::PlanarPoseComponent
          name: planar_pose_homography
          param: [{from: $(var params)}]
          remap:
            - {from: pose/tracking, to: homography/pose/tracking}
            - {from: pose/camera, to: homography/pose/camera}
            - {from: tf, to: homography/tf}
            - {from: tf_static, to: correction/tf_static}
        - pkg: mpar
          plugin: mpar::projection_planar::ProjectionPlanarComponent
          name: projection_planar
          param: [{from: $(var params)}]
          remap:
            - {from: projector/image, to: projection/content}
            - {from: projector/camera_info, to: correction/projector/camera_info}
        - pkg: mpar
          plugin: mpar::projection_check::ProjectionCheckComponent
          name: projection_check
          param:
            - {from: $(var params)}
            - {name: run_label, value: $(var run_label)}
            - {name: correction, value: $(var correction)}
            - {name: schedule.mode, value: $(var check_mode)}
            - {name: schedule.period_frames, value: $(var check_period)}
            - {name: csv_file, value: $(var output_dir)/projection_check.csv}
            - {name: report_dir, value: $(var output_dir)/report}
        - {pkg: mpar, plugin: mpar::projector_output::ProjectorOutputComponent, name: projector_output, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::projection_evaluator::ProjectionEvaluatorComponent
          name: projection_evaluator
          param:
            - {from: $(var params)}
            - {name: frames, value: $(var frames)}
            - {name: output_dir, value: $(var output_dir)}
            - {name: csv_file, value: $(var output_dir)/projection_error.csv}
          remap: [{from: projector/camera_info, to: correction/projector/camera_info}]
