# SPDX-License-Identifier: Apache-2.0
# Parameters of the rig calibration on the real rig (bringup/robot_calibrate.launch.yaml).
# Relative paths are resolved against the package share directory. Wall time.

camera_capture:
  ros__parameters:
    fourcc: MJPG
    # The camera's current file (its resolution is what the capture opens); the calibration
    # writes the new one into calibration_dir.
    camera_info_file: params/calibration/camera.yaml
    report_period_s: 10.0

projector_output:
  ros__parameters:
    sink: window
    screen_x: 1920

calibration:
  ros__parameters:
    # A realtime camera shows a new projector image two to three frames after it is sent
    # (projector input lag + the exposure under way): skip three to be safe.
    settle_frames: 3
    still_frames: 5
    # A 1280x720 camera on a 1920x1080 projector: one camera pixel covers ~2 projector pixels at
    # typical throw; 4-pixel stripes are the finest it resolves (README, "Choosing the codes").
    gray_code.skipped_low_bits: 2
    gray_code.min_contrast: 15.0
    gray_code.min_direct_range: 40.0
    view.local_homography.outlier_threshold_px: 4.0
    view.local_homography.window_px: 41
    view.local_homography.min_valid_fraction: 0.5
