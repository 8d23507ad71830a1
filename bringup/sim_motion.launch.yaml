# SPDX-License-Identifier: Apache-2.0
# Planar MPAR on a moving simulated rig (issue 15): the rig drives along the wall, turns and
# stops and goes (params/sim_rig_motion.yaml) with a modelled time line (exposure, transfer,
# pipeline, projector refresh and display lag; params/sim_motion.yaml), in lock-step so that
# every run gives the same figures. Each camera frame's content is drawn three times side by
# side: for the measured pose (off), predicted to photon time from vision alone (vision), and
# fused with the robot's odometry and IMU (odometry); `loop` names the one the projector shows.
# The evaluator scores every shown frame against the true rig pose over the interval it is on
# the wall (mean-position error and smear) per phase of the trajectory.
#   mpar_launch bringup/sim_motion.launch.yaml [loop:=odometry|vision|off] [frames:=900]
#     [output_dir:=mpar_motion_output] [latency_file:=params/latency_sim_motion.yaml]
#     [rig_file:=params/sim_rig_motion.yaml] [overrides:=params/overrides/sim_motion_realtime.yaml (real time)]
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_motion.yaml}
  - arg: {name: overrides, default: $(var params),
          description: "a second parameter file on top of params (e.g. params/overrides/sim_motion_realtime.yaml)"}
  - arg: {name: frames, default: "900"}
  - arg: {name: output_dir, default: mpar_motion_output}
  - arg: {name: rig_file, default: params/sim_rig_motion.yaml, description: "the moving simulated rig"}
  - arg: {name: latency_file, default: params/latency_sim_motion.yaml, description: "what sim_latency measured (publish_to_photon_s)"}
  - arg: {name: loop, default: odometry, description: "the projection the projector shows: odometry | vision | off"}
  - node_container:
      pkg: mpar
      exec: mpar_container
      name: mpar_sim_motion
      namespace: $(var ns)
      threads: 2
      composable_node:
        - pkg: mpar
          plugin: mpar::sim_rig::SimRigComponent
          name: sim_rig
          param:
            - {from: $(var params)}
            - {from: $(var overrides)}
            - {name: rig_file, value: $(var rig_file)}
            - {name: max_steps, value: $(var frames)}
          remap:
            - {from: projector/image, to: $(var loop)/projector/image}
        - pkg: mpar
          plugin: mpar::apriltag::AprilTagDetectorComponent
          name: apriltag_detector
          param: [{from: $(var params)}, {from: $(var overrides)}]
        - pkg: mpar
          plugin: mpar::planar_pose::PlanarPoseComponent
          name: planar_pose
          param: [{from: $(var params)}, {from: $(var overrides)}]
        - pkg: mpar
          plugin: mpar::projection_planar::ProjectionPlanarComponent
          name: projection_planar
          param:
            - {from: $(var params)}
            - {from: $(var overrides)}
            - {name: prediction.latency_file, value: $(var latency_file)}
          remap:
            - {from: projector/image, to: odometry/projector/image}
            - {from: projection/frame_timing, to: odometry/projection/frame_timing}
            - {from: projection/status, to: odometry/projection/status}
        - pkg: mpar
          plugin: mpar::projection_planar::ProjectionPlanarComponent
          name: projection_planar_vision
          param:
            - {from: $(var params)}
            - {from: $(var overrides)}
            - {name: prediction.latency_file, value: $(var latency_file)}
          remap:
            - {from: projector/image, to: vision/projector/image}
            - {from: projection/frame_timing, to: vision/projection/frame_timing}
            - {from: projection/status, to: vision/projection/status}
        - pkg: mpar
          plugin: mpar::projection_planar::ProjectionPlanarComponent
          name: projection_planar_off
          param: [{from: $(var params)}, {from: $(var overrides)}]
          remap:
            - {from: projector/image, to: off/projector/image}
            - {from: projection/frame_timing, to: off/projection/frame_timing}
            - {from: projection/status, to: off/projection/status}
        - pkg: mpar
          plugin: mpar::projector_output::ProjectorOutputComponent
          name: projector_output
          param: [{from: $(var params)}, {from: $(var overrides)}]
          remap:
            - {from: projector/image, to: $(var loop)/projector/image}
        - pkg: mpar
          plugin: mpar::projection_evaluator::ProjectionEvaluatorComponent
          name: projection_evaluator
          param:
            - {from: $(var params)}
            - {from: $(var overrides)}
            - {name: frames, value: $(var frames)}
            - {name: output_dir, value: $(var output_dir)/odometry}
          remap: [{from: projection/frame_timing, to: odometry/projection/frame_timing}]
        - pkg: mpar
          plugin: mpar::projection_evaluator::ProjectionEvaluatorComponent
          name: projection_evaluator_vision
          param:
            - {from: $(var params)}
            - {from: $(var overrides)}
            - {name: output_dir, value: $(var output_dir)/vision}
          remap: [{from: projection/frame_timing, to: vision/projection/frame_timing}]
        - pkg: mpar
          plugin: mpar::projection_evaluator::ProjectionEvaluatorComponent
          name: projection_evaluator_off
          param:
            - {from: $(var params)}
            - {from: $(var overrides)}
            - {name: output_dir, value: $(var output_dir)/off}
          remap: [{from: projection/frame_timing, to: off/projection/frame_timing}]
