# SPDX-License-Identifier: Apache-2.0
# Non-planar MPAR on the moving simulated corner (issue 15): the rig drives along wall_a, turns and
# stops and goes (params/sim_rig_corner_motion.yaml); the tag pose initialises ICP tracking of every
# depth frame, and the BIM model's plan is rendered twice side by side: predicted to photon time
# with the odometry (the one the projector shows) and for the measured ICP pose (off). The
# evaluators score each shown frame at the model's planned points over its interval on the wall.
#   mpar_launch bringup/sim_corner_motion.launch.yaml [frames:=450] [output_dir:=mpar_corner_motion_output]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_corner_motion.yaml}
  - arg: {name: frames, default: "450"}
  - arg: {name: output_dir, default: mpar_corner_motion_output}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_sim_corner_motion
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::sim_rig::SimRigComponent
          name: sim_rig
          param: [{from: $(var params)}, {name: max_steps, value: $(var frames)}]
          remap: [{from: projector/image, to: odometry/projector/image}]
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
          param: [{from: $(var params)}]
          remap:
            - {from: projector/image, to: odometry/projector/image}
            - {from: projection/frame_timing, to: odometry/projection/frame_timing}
            - {from: projection/status, to: odometry/projection/status}
        - pkg: mpar
          plugin: mpar::projection_render::ProjectionRenderComponent
          name: projection_render_off
          param: [{from: $(var params)}]
          remap:
            - {from: projector/image, to: off/projector/image}
            - {from: projection/frame_timing, to: off/projection/frame_timing}
            - {from: projection/status, to: off/projection/status}
        - pkg: mpar
          plugin: mpar::projector_output::ProjectorOutputComponent
          name: projector_output
          param: [{from: $(var params)}]
          remap: [{from: projector/image, to: odometry/projector/image}]
        - pkg: mpar
          plugin: mpar::projection_evaluator::ProjectionEvaluatorComponent
          name: projection_evaluator
          param: [{from: $(var params)}, {name: frames, value: $(var frames)}, {name: output_dir, value: $(var output_dir)/odometry}]
          remap: [{from: projection/frame_timing, to: odometry/projection/frame_timing}]
        - pkg: mpar
          plugin: mpar::projection_evaluator::ProjectionEvaluatorComponent
          name: projection_evaluator_off
          param: [{from: $(var params)}, {name: output_dir, value: $(var output_dir)/off}]
          remap: [{from: projection/frame_timing, to: off/projection/frame_timing}]
