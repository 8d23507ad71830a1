# SPDX-License-Identifier: Apache-2.0
# Parameters of the simulated latency calibration (bringup/sim_latency.launch.yaml): the sim steps
# in lock-step with the latency_calibration node, which flips the projector between dark and bright
# and times each change in the camera frames (the scene: sim_rig's default, the planar wall).
# Relative paths: the share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
    # Still poses (3 s each): a moving view changes the grey the flips are timed on.
    rig_file: params/sim_rig_calibrate.yaml  # sim_latency.launch.yaml's rig_file:= argument sets it
    mode: lockstep
    lockstep_timeout_s: 1.0
    publish_depth: false
    wait_for_subscribers: 1
    # The sim's time model: a 16 ms exposure rendered as 8 sub-frames (the changed fraction of a
    # frame in steps of 1/8), 4 ms transfer, 2 ms of modelled processing, 15 ms display lag; the
    # refresh at 59 Hz is not locked to the 30 Hz camera (as on hardware), so the publishes sweep the
    # refresh phase and the onsets the phase of the exposures.
    camera_exposure_s: 0.016
    exposure_samples: 8
    transfer_delay_s: 0.004
    processing_delay_s: 0.002
    display_lag_s: 0.015
    projector_refresh_hz: 59.0

latency_calibration:
  ros__parameters:
    # In lock-step the sim models the publish moment: a wall-clock delay would change nothing.
    publish_dither_s: 0.0
    camera_exposure_s: 0.016  # the sim's (0 = unknown: frame-period resolution)
    output_file: mpar_latency_calibration.yaml
    # The sim integrates the exposure in 8 sub-frames: an onset is known to half a 2 ms step.
    onset_tolerance_s: 0.0015
