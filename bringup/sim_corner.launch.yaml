# Non-planar MPAR on the simulated corner, every component composed in one process: tag pose ->
# ICP tracking of the depth camera against the BIM model -> rendered projection.
# mpar_launch bringup/sim_corner.launch.yaml [mode:=textured|line_pattern] [frames:=135] [output_dir:=mpar_corner_output]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_corner.yaml}
  - arg: {name: mode, default: textured}
  - arg: {name: frames, default: "135"}
  - arg: {name: output_dir, default: mpar_corner_output}
  - arg: {name: rig_file, default: params/sim_rig_corner.yaml}
  - arg: {name: calibration_dir, default: "", description: "folder of camera.yaml, projector.yaml, camera_projector_extrinsics.yaml (mpar_calibrate's) the pipeline is told instead of the rig file's given calibration"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_sim_corner
      namespace: $(var ns)
      threads: 2
      composable_node:
        - {pkg: mpar, plugin: mpar::sim_rig::SimRigComponent, name: sim_rig, param: [{from: $(var params)}, {name: rig_file, value: $(var rig_file)}, {name: given_calibration_dir, value: $(var calibration_dir)}]}
        - {pkg: mpar, plugin: mpar::apriltag::AprilTagDetectorComponent, name: apriltag_detector, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::planar_pose::PlanarPoseComponent
          name: planar_pose
          param: [{from: $(var params)}]
          remap:
            - {from: pose/tracking, to: tag/pose/tracking}
            - {from: pose/camera, to: tag/pose/camera}
            - {from: tf, to: tag/tf}
        - {pkg: mpar, plugin: mpar::icp::IcpTrackerComponent, name: icp_tracker, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::projection_render::ProjectionRenderComponent
          name: projection_render
          param: [{from: $(var params)}, {name: mode, value: $(var mode)}]
        - {pkg: mpar, plugin: mpar::projector_output::ProjectorOutputComponent, name: projector_output, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::projection_evaluator::ProjectionEvaluatorComponent
          name: projection_evaluator
          param:
            - {from: $(var params)}
            - {name: frames, value: $(var frames)}
            - {name: output_dir, value: $(var output_dir)}
            - {name: csv_file, value: $(var output_dir)/projection_error.csv}
