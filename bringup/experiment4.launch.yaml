# The paper's experiment 4 measured by the rig's own camera (issue 14): the non-planar pipeline
# (tag-initialised ICP on depth, rendered projection) on the simulated corner, 90/100/110 cm x
# -30/0/+30 deg, with projection_check between the projection and the projector. Each check is a
# dark reference frame, then dots on the floor and both walls, found in the camera frame and taken
# to their as-planned plane by the tracked camera pose's ray; written with the simulator's truth
# beside them; the report (HTML, SVG figures, summary) is written when the run ends.
#   mpar_launch bringup/experiment4.launch.yaml [rig_file:=params/sim_rig_corner_given.yaml] [calibration_dir:=DIR]
#     [correction:=true] [run_label:=my_run] [output_dir:=experiment4_output] [frames:=135]
# The default rig file tells the pipeline the true calibration; the _given one a calibration off by
# 1 % projector focal length, 2 mm and 0.3 deg; calibration_dir: what mpar_calibrate estimated.
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/experiment4.yaml}
  - arg: {name: frames, default: "135"}
  - arg: {name: output_dir, default: experiment4_output}
  - arg: {name: mode, default: textured}
  - arg: {name: rig_file, default: params/sim_rig_corner.yaml, description: "the simulated rig and the calibration it tells the pipeline"}
  - arg: {name: calibration_dir, default: "", description: "folder of mpar_calibrate's files the pipeline is told instead"}
  - arg: {name: correction, default: "false", description: "true: the camera-measured marks correct the projector calibration"}
  - arg: {name: run_label, default: true_calibration, description: "the CSV run column (a YAML bool or number is refused)"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_experiment4
      namespace: $(var ns)
      threads: 2
      composable_node:
        - {pkg: mpar, plugin: mpar::sim_rig::SimRigComponent, name: sim_rig, param: [{from: $(var params)}, {name: rig_file, value: $(var rig_file)}, {name: given_calibration_dir, value: $(var calibration_dir)}]}
        - {pkg: mpar, plugin: mpar::apriltag::AprilTagDetectorComponent, name: apriltag_detector, param: [{from: $(var params)}]}
        # The pose nodes take tf_static from projection_check: the same, with the camera ->
        # projector calibration in force.
        - pkg: mpar
          plugin: mpar::planar_pose::PlanarPoseComponent
          name: planar_pose
          param: [{from: $(var params)}]
          remap:
            - {from: pose/tracking, to: tag/pose/tracking}
            - {from: pose/camera, to: tag/pose/camera}
            - {from: tf, to: tag/tf}
            - {from: tf_static, to: correction/tf_static}
        - pkg: mpar
          plugin: mpar::icp::IcpTrackerComponent
          name: icp_tracker
          param: [{from: $(var params)}]
          remap: [{from: tf_static, to: correction/tf_static}]
        - pkg: mpar
          plugin: mpar::projection_render::ProjectionRenderComponent
          name: projection_render
          param: [{from: $(var params)}, {name: mode, value: $(var mode)}]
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
