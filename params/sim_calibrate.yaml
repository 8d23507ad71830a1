# SPDX-License-Identifier: Apache-2.0
# Parameters of the simulated rig calibration (bringup/sim_calibrate.launch.yaml): the sim steps
# in lock-step with the calibration node, which shows the Gray code patterns and captures a view
# at each pose of params/sim_rig_calibrate.yaml's pose set. Relative paths: the share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
    rig_file: params/sim_rig_calibrate.yaml  # sim_calibrate.launch.yaml's rig_file:= argument sets it
    mode: lockstep
    lockstep_timeout_s: 5.0  # a solve or a decode takes longer than a frame: the sim waits for it
    publish_depth: false
    wait_for_subscribers: 1

calibration:
  ros__parameters:
    # One camera pixel covers ~2.5 projector pixels: stripes of 4 projector pixels are the finest
    # the camera resolves (components/calibration/README.md, "Choosing the codes").
    gray_code.skipped_low_bits: 2
    # Decodes are 4-pixel blocks: a correct one is up to 2 px from the local fit.
    view.local_homography.outlier_threshold_px: 3.0
    # The simulator's views, as sim_planar.yaml's detector: decimate 2 with blur finds every tag.
    detector.quad_decimate: 2.0
    detector.adaptive_decimation: false
    detector.quad_sigma_px: 0.8
    detector.min_white_black_diff: 5
