# Planar MPAR on the simulated rig, every component composed in one process (zero-copy).
# mpar_launch bringup/sim_planar.launch.yaml [frames:=324] [output_dir:=mpar_demo_output] [rig_file:=params/sim_rig.yaml]
#   [calibration_dir:=DIR: the pipeline is told the calibration mpar_calibrate wrote there]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_planar.yaml}
  - arg: {name: frames, default: "324"}
  - arg: {name: output_dir, default: mpar_demo_output}
  - arg: {name: rig_file, default: params/sim_rig_experiment3.yaml, description: "the simulated rig (sim_rig.yaml: with calibration error and focal drift)"}
  - arg: {name: calibration_dir, default: "", description: "folder of camera.yaml, projector.yaml, camera_projector_extrinsics.yaml (mpar_calibrate's) the pipeline is told instead of the rig file's given calibration"}
  - arg: {name: occlusion_intervals_s, default: "[]", description: "sim-time [start, end] pairs in which the tags are covered"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_sim_planar
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::sim_rig::SimRigComponent
          name: sim_rig
          param: [{from: $(var params)}, {name: rig_file, value: $(var rig_file)}, {name: occlusion_intervals_s, value: $(var occlusion_intervals_s)}, {name: given_calibration_dir, value: $(var calibration_dir)}]
        - {pkg: mpar, plugin: mpar::apriltag::AprilTagDetectorComponent, name: apriltag_detector, param: [{from: $(var params)}]}
        - {pkg: mpar, plugin: mpar::planar_pose::PlanarPoseComponent, name: planar_pose, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::planar_pose::PlanarPoseComponent
          name: planar_pose_homography
          param: [{from: $(var params)}]
          remap:
            - {from: pose/tracking, to: homography/pose/tracking}
            - {from: pose/camera, to: homography/pose/camera}
            - {from: tf, to: homography/tf}
        - {pkg: mpar, plugin: mpar::projection_planar::ProjectionPlanarComponent, name: projection_planar, param: [{from: $(var params)}]}
        - {pkg: mpar, plugin: mpar::projector_output::ProjectorOutputComponent, name: projector_output, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::projection_evaluator::ProjectionEvaluatorComponent
          name: projection_evaluator
          param:
            - {from: $(var params)}
            - {name: frames, value: $(var frames)}
            - {name: output_dir, value: $(var output_dir)}
            - {name: csv_file, value: $(var output_dir)/projection_error.csv}
