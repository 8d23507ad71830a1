# SPDX-License-Identifier: Apache-2.0
# Parameters of the simulated latency calibration (bringup/sim_latency.launch.yaml): the sim steps
# in lock-step with the latency_calibration node, which flips the projector between dark and bright
# and times each change in the camera frames. Relative paths: the share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
    scene_file: params/scene_planar_wall.yaml
    rig_file: params/sim_rig_experiment3.yaml  # sim_latency.launch.yaml's rig_file:= argument sets it
    mode: lockstep
    lockstep_timeout_s: 1.0
    publish_depth: false
    wait_for_subscribers: 1
    # The sim's time model (camera_exposure_s, transfer_delay_s, projector_refresh_hz, display_lag_s,
    # processing_delay_s) is set here once sim_rig has it; without it the answer to frame k is on the
    # wall for all of frame k + 1 (exposure 0, no refresh).

latency_calibration:
  ros__parameters:
    # In lock-step the sim models the publish moment: a wall-clock delay would change nothing.
    publish_dither_s: 0.0
    # camera_exposure_s: the sim's exposure, set to sim_rig's camera_exposure_s once the sim has one
    # (the default 0 = unknown: frame-period resolution).
    output_file: mpar_latency_calibration.yaml
