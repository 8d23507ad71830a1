# Records a small bag from the simulated rig, ground truth included: the regeneration command of
# tests/data/ (see tests/data/README.md). With pipeline:=true the planar pipeline runs in
# lock-step with the sim (its outputs are recorded for reference); else the sim runs on its own.
#   mpar_launch bringup/record_sim_bag.launch.yaml output:=tests/data/planar_wall.mcap
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/record_sim_bag.yaml}
  - arg: {name: scene_file, default: params/scene_planar_wall.yaml}
  - arg: {name: rig_file, default: params/sim_rig_experiment3.yaml}
  - arg: {name: mode, default: lockstep}
  - arg: {name: publish_depth, default: "false"}
  - arg: {name: frames, default: "8"}
  - arg: {name: wait_for_subscribers, default: "2", description: "camera subscriptions the sim waits for: the recorder, and the detector if the pipeline runs"}
  - arg: {name: output, default: sim.mcap}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_record_sim_bag
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::sim_rig::SimRigComponent
          name: sim_rig
          param:
            - {from: $(var params)}
            - {name: scene_file, value: $(var scene_file)}
            - {name: rig_file, value: $(var rig_file)}
            - {name: mode, value: $(var mode)}
            - {name: publish_depth, value: $(var publish_depth)}
            - {name: wait_for_subscribers, value: $(var wait_for_subscribers)}
        - {pkg: mpar, plugin: mpar::apriltag::AprilTagDetectorComponent, name: apriltag_detector, param: [{from: $(var params)}]}
        - {pkg: mpar, plugin: mpar::planar_pose::PlanarPoseComponent, name: planar_pose, param: [{from: $(var params)}]}
        - {pkg: mpar, plugin: mpar::projection_planar::ProjectionPlanarComponent, name: projection_planar, param: [{from: $(var params)}]}
        - pkg: mpar
          plugin: mpar::bag::RecorderComponent
          name: recorder
          param:
            - {from: $(var params)}
            - {name: output, value: $(var output)}
            - {name: stop_count, value: $(var frames)}
