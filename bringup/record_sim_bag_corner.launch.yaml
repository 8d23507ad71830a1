# Records the small corner-scene bag of tests/data/ (see tests/data/README.md): the simulated corner
# rig with depth, the non-planar pipeline in lock-step with it (its ICP pose is recorded for
# reference), and the recorder; ground truth included.
#   mpar_launch bringup/record_sim_bag_corner.launch.yaml output:=tests/data/corner.mcap
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/record_sim_bag_corner.yaml}
  - arg: {name: frames, default: "6"}
  - arg: {name: output, default: corner.mcap}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_record_sim_bag_corner
      namespace: $(var ns)
      threads: 2
      composable_node:
        # Waits for the recorder's and the detector's camera subscriptions before the first step.
        - {pkg: mpar, plugin: mpar::sim_rig::SimRigComponent, name: sim_rig, param: [{from: $(var params)}, {name: wait_for_subscribers, value: 2}]}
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
        - {pkg: mpar, plugin: mpar::projection_render::ProjectionRenderComponent, name: projection_render, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::bag::RecorderComponent
          name: recorder
          param:
            - {from: $(var params)}
            - {name: output, value: $(var output)}
            - {name: stop_count, value: $(var frames)}
