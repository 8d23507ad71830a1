# SPDX-License-Identifier: Apache-2.0
# Parameters of the moving planar rig (bringup/sim_motion.launch.yaml, issue 15): the rig drives
# along the wall (params/sim_rig_motion.yaml: lateral at 0.25 and 0.5 m/s, turning at 20 deg/s,
# stop-and-go at 1 m/s^2) in lock-step with a modelled time line, so every run gives the same
# figures: the camera exposes 8 ms (3 sub-frames averaged: motion blur), its frame is published
# 5 ms after the exposure, the pipeline is modelled to take 15 ms, and the projector shows a frame
# from its next 60 Hz refresh plus a display lag of two refreshes (33.3 ms, a DLP projector's
# frame processing), until the next one replaces it: first light 66.7 ms after mid-exposure. The
# camera is locked to the projector's refresh (triggered by it, as camera-projector rigs are), so
# the latency is the same for every frame.
# Three projection nodes draw each camera frame's content side by side: for the measured pose
# (no prediction), predicted from vision alone, and fused with the odometry; the one named by the
# launch argument closes the loop.
# Relative paths are resolved against the package share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
    rig_file: params/sim_rig_motion.yaml
    mode: lockstep
    lockstep_timeout_s: 1.0
    publish_depth: false
    camera_exposure_s: 0.008
    exposure_samples: 3
    transfer_delay_s: 0.005
    processing_delay_s: 0.015
    display_lag_s: 0.033333
    wait_for_subscribers: 1

apriltag_detector:
  ros__parameters:
    # As in params/sim_planar.yaml (tuned to the simulator's rendered views).
    quad_decimate: 2.0
    adaptive_decimation: false
    quad_sigma_px: 0.8
    min_white_black_diff: 5

planar_pose:
  ros__parameters: {}  # every parameter at its default (component README, Parameters)

# The loop's projection (and the odometry-fused column): mode odometry.
projection_planar:
  ros__parameters:
    prediction:
      mode: odometry
      latency_file: params/latency_sim_motion.yaml  # what bringup/sim_latency.launch.yaml measured

projection_planar_vision:
  ros__parameters:
    prediction:
      mode: vision
      latency_file: params/latency_sim_motion.yaml

projection_planar_off:
  ros__parameters: {}  # prediction off: the content is drawn for the camera frame's measured pose

projector_output:
  ros__parameters:
    sink: "null"

# One evaluator per projection: each scores its frames at photon time against the shown intervals
# (frames of the same camera stamp are on the wall over the same interval); the first ends the run.
projection_evaluator:
  ros__parameters:
    frames: 900
    png_every_n: 300
    status_period_s: 5.0

projection_evaluator_vision:
  ros__parameters:
    png_every_n: 0
    status_period_s: 0.0
    shutdown_when_done: false

projection_evaluator_off:
  ros__parameters:
    png_every_n: 0
    status_period_s: 0.0
    shutdown_when_done: false
