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
    # The pose set of sim_rig_calibrate.yaml lasts 14 x 3 s of sim time; then the sim holds the
    # last pose, so the run solves with the views it has.
    max_duration_s: 42.0
    # One camera pixel covers ~2.5 projector pixels: stripes of 4 projector pixels are the finest
    # the camera resolves (components/calibration/README.md, "Choosing the codes").
    gray_code.skipped_low_bits: 2
    # Thresholds from the sweep on the sim's frames (components/sim_rig/README.md): at 15 / 40
    # every bright lit pixel decodes and no dim tag cell decodes wrongly (at 8 / 20 about 550
    # pixels per view do, > 3.5 px off).
    gray_code.min_contrast: 15.0
    gray_code.min_direct_range: 40.0
    # Decodes are 4-pixel blocks: a correct one is up to ~2.8 px from the local fit (block half
    # width plus its slope across the window), ~1.3 px more at a stripe edge. A 41 px window
    # averages more of them (tag corners max 0.08-0.12 px vs 0.13-0.20 at 31); corner windows are
    # only 56-77 % lit (the black tag), so half of the window is enough.
    view.local_homography.outlier_threshold_px: 4.0
    view.local_homography.window_px: 41
    view.local_homography.min_valid_fraction: 0.5
    # The simulator's views, as sim_planar.yaml's detector: decimate 2 with blur finds every tag.
    detector.quad_decimate: 2.0
    detector.adaptive_decimation: false
    detector.quad_sigma_px: 0.8
    detector.min_white_black_diff: 5
