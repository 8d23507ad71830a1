# SPDX-License-Identifier: Apache-2.0
# Simulated rig for structured-light calibration (issue 13; bringup sim_calibrate, params/sim_calibrate.yaml):
# the simulator renders with params/sim_rig.yaml's TRUE calibration, and the pipeline is GIVEN
# params/sim_rig.yaml's given calibration (what a user's stale calibration files say), so the
# calibration has a known error to remove and a known truth to be checked against.
# Frames are optical (x right, y down, z forward); T_a_b maps frame-b coordinates into frame a.
# Poses: {translation_m, rotation_rpy_deg} with R = Rz(yaw) Ry(pitch) Rx(roll), degrees, or a
# look-at {eye_m, target_m, up}. Intrinsics in the OpenCV pixel convention. Units in key names.
seed: 42                      # drives image/depth noise

# --- truth: what the simulator renders with (= params/sim_rig.yaml) ---------------------------
rgb_camera: {width: 1280, height: 720, fx: 605.0, fy: 604.6, cx: 638.7, cy: 367.2, near_m: 0.1, far_m: 10.0}
depth_camera: {width: 640, height: 576, fx: 504.2, fy: 504.4, cx: 321.2, cy: 330.5, near_m: 0.5, far_m: 3.86}
# Short-throw: throw ratio 0.8 (fx = 0.8 * 1920); principal point low, the image is thrown upward.
projector: {width: 1920, height: 1080, fx: 1536.0, fy: 1536.0, cx: 960.0, cy: 880.0, near_m: 0.1, far_m: 10.0}
true_extrinsics:
  T_camera_projector: {translation_m: [0.015, 0.10, 0.01], rotation_rpy_deg: [-2.0, 0.8, 0.3]}
  T_camera_depth: {translation_m: [-0.032, -0.002, 0.004], rotation_rpy_deg: [-6.0, 0.0, 0.0]}

# --- what the pipeline is given (= params/sim_rig.yaml's given_calibration) -------------------
given_calibration:
  rgb_camera: {width: 1280, height: 720, fx: 606.1, fy: 605.5, cx: 639.4, cy: 366.8, near_m: 0.1, far_m: 10.0}
  depth_camera: {width: 640, height: 576, fx: 504.2, fy: 504.4, cx: 321.2, cy: 330.5, near_m: 0.5, far_m: 3.86}
  projector: {width: 1920, height: 1080, fx: 1531.0, fy: 1532.0, cx: 958.5, cy: 882.0, near_m: 0.1, far_m: 10.0}
  T_camera_projector: {translation_m: [0.013, 0.102, 0.01], rotation_rpy_deg: [-1.8, 0.8, 0.3]}
  T_camera_depth: {translation_m: [-0.032, -0.002, 0.004], rotation_rpy_deg: [-6.0, 0.0, 0.0]}

# camera pixel = clamp(exposure * albedo * (ambient + projector_brightness * (projector_rgb / 255)^projector_gamma))
# A real projector's response (gamma 2.2) and room light: the decoder must work on both.
lighting: {ambient: 0.35, projector_brightness: 0.8, projector_gamma: 2.2}
# Exposure 0.8: the white poster under the full projector (0.35 + 0.8 of white) stays below 255,
# as a user sets a camera for calibration. At 1.0 it clips, which biases the tag corners (the edge
# fit sees a clipped, blurred step): measured camera RMS 0.153 px, projector 0.406 px and focal
# lengths off by 0.18 % instead of 0.073 / 0.209 px and 0.05 % (tests/calibration, 11 views).
image_noise: {exposure: 0.8, blur_sigma_px: 0.5, gaussian_sigma: 2.0}   # sigma in grey levels
depth_noise: {sigma_a_m: 0.001, sigma_b_per_m: 0.0015}                  # sigma_z = a + b z^2
# Off: the focal drift with distance (params/sim_rig.yaml) changes the projector's intrinsics from
# pose to pose, which one static calibration cannot represent; with it on, the truth to compare a
# calibration with would differ at every pose.
projector_focal_change: {enabled: false, reference_distance_m: 1.0, relative_change_per_m: -0.02}

trajectory:
  type: fixed                 # fixed | sweep | random (only the selected block is required)
  anchor: projector           # the frame the poses place (camera | projector)
  loop: false                 # hold the last pose once the pose set is done
  fixed:
    # Long enough at each pose for the whole Gray code sequence in lock-step (38 patterns + the
    # still check + the verify frame: ~45 frames at 30 Hz) plus the tag detection.
    dwell_s: 3.0
    # Projector poses in front of the wall poster (tags ids 0-13, x in [-0.5, 0.5] m, y in
    # [-0.125, 0.125] m, wall z = 0) at 0.8-1.4 m, tilted about both axes. The projector throws its
    # image upward (principal point low), so it aims below the poster. A test (test_sim_rig,
    # SimRigCalibrate) checks that >= 10 of the 14 tags are in the camera image and in the
    # projector's lit area at every pose, and that the tags land in different parts of both images.
    # Per pose (test_sim_rig prints them): tags in both images, poster distance from the camera,
    # tilt of the wall about the camera's vertical (yaw) and horizontal (pitch) axes.
    poses:
      - {eye_m: [0.00, -0.15, 1.00], target_m: [0.00, -0.24, 0.0], up: [0.0, 1.0, 0.0]}   # 14, 1.00 m, yaw -1, pitch +3
      - {eye_m: [0.75, -0.10, 1.00], target_m: [0.32, -0.34, 0.0], up: [0.0, 1.0, 0.0]}   # 14, 1.19 m, -25, +10
      - {eye_m: [-0.75, -0.10, 1.00], target_m: [-0.34, -0.34, 0.0], up: [0.0, 1.0, 0.0]} # 14, 1.18 m, +22, +11
      - {eye_m: [0.00, 0.30, 0.95], target_m: [0.00, -0.48, 0.0], up: [0.0, 1.0, 0.0]}    # 14, 0.95 m, -1, +37
      - {eye_m: [0.00, -0.75, 1.00], target_m: [0.00, -0.16, 0.0], up: [0.0, 1.0, 0.0]}   # 14, 1.26 m, -1, -33
      - {eye_m: [0.30, 0.30, 0.90], target_m: [-0.18, -0.16, 0.0], up: [0.0, 1.0, 0.0]}   # 12, 0.99 m, -31, +22
      - {eye_m: [-0.30, 0.30, 0.90], target_m: [0.18, -0.16, 0.0], up: [0.0, 1.0, 0.0]}   # 12, 0.99 m, +29, +22
      - {eye_m: [0.50, -0.65, 1.10], target_m: [0.30, -0.52, 0.0], up: [0.0, 1.0, 0.0]}   # 14, 1.27 m, -11, -9
      - {eye_m: [-0.45, -0.70, 1.10], target_m: [-0.38, -0.52, 0.0], up: [0.0, 1.0, 0.0]} # 12, 1.25 m, +3, -11
      - {eye_m: [0.00, 0.00, 1.40], target_m: [0.40, -0.40, 0.0], up: [0.0, 1.0, 0.0]}    # 12, 1.32 m, +16, +13
      - {eye_m: [0.20, -0.20, 1.40], target_m: [-0.46, -0.16, 0.0], up: [0.0, 1.0, 0.0]}  # 12, 1.37 m, -26, -4
      - {eye_m: [-0.35, 0.10, 0.85], target_m: [0.04, -0.36, 0.0], up: [0.0, 1.0, 0.0]}   # 12, 0.89 m, +26, +24
      - {eye_m: [0.35, -0.45, 0.85], target_m: [0.04, -0.16, 0.0], up: [0.0, 1.0, 0.0]}   # 14, 1.03 m, -22, -20
      - {eye_m: [0.45, -0.45, 1.30], target_m: [-0.40, -0.52, 0.0], up: [0.0, 1.0, 0.0]}  # 12, 1.33 m, -34, 0
