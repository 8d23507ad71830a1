# SPDX-License-Identifier: Apache-2.0
# Parameters of the moving corner rig (bringup/sim_corner_motion.launch.yaml, issue 15): the
# corner of params/sim_corner.yaml with the rig driving along wall_a, turning and stopping and
# going (params/sim_rig_corner_motion.yaml), ICP tracking at 15 Hz, in lock-step with the time line
# of params/sim_motion.yaml (8 ms exposure in 3 sub-frames, 5 ms transfer, 15 ms modelled
# pipeline, 60 Hz refresh locked to the camera, 33.3 ms display lag: the same display latency,
# params/latency_sim_motion.yaml). Two projection_render nodes draw each frame side by side:
# predicted to photon time with the odometry, and for the measured (ICP) pose.
# Relative paths: package share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
    scene_file: params/scene_corner.yaml
    rig_file: params/sim_rig_corner_motion.yaml
    mode: lockstep
    rate_hz: 15.0
    lockstep_timeout_s: 1.0
    camera_exposure_s: 0.008
    exposure_samples: 3
    transfer_delay_s: 0.005
    processing_delay_s: 0.015
    display_lag_s: 0.033333
    wait_for_subscribers: 1

apriltag_detector:
  ros__parameters:
    # As in params/sim_corner.yaml (tuned to the simulator's rendered views).
    quad_decimate: 2.0
    adaptive_decimation: false
    quad_sigma_px: 0.8
    min_white_black_diff: 5

planar_pose:
  ros__parameters:
    tag_map_file: params/tag_map_corner.yaml
    min_tags_ok: 1

icp_tracker:
  ros__parameters: {}  # every parameter at its default (component README, Parameters)

projection_render:
  ros__parameters:
    textured_render_scale: 0.5
    max_pose_age_s: 0.2
    prediction:
      mode: odometry
      latency_file: params/latency_sim_motion.yaml  # the same time line as sim_motion.yaml

projection_render_off:
  ros__parameters:
    textured_render_scale: 0.5
    max_pose_age_s: 0.2

projector_output:
  ros__parameters:
    sink: "null"

projection_evaluator:
  ros__parameters:
    scene_file: params/scene_corner.yaml
    bim_file: params/bim_corner.yaml
    frames: 450
    png_every_n: 0
    status_period_s: 5.0

projection_evaluator_off:
  ros__parameters:
    scene_file: params/scene_corner.yaml
    bim_file: params/bim_corner.yaml
    png_every_n: 0
    status_period_s: 0.0
    shutdown_when_done: false
