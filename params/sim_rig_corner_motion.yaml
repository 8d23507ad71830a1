# SPDX-License-Identifier: Apache-2.0
# Simulated rig on a moving robot base in the corner scene (params/scene_corner.yaml; issue 15):
# the calibration of params/sim_rig_corner.yaml (true calibration, no focal drift), the rig mounted
# on base_link, and the motion phases of params/sim_rig_motion.yaml in front of wall_a (the plane
# y = 0) and its tag (id 0 at x 0.6, z 0.7): the camera 1.0 m from wall_a, 0.8 m above the floor,
# wall_b (x = 0) and the floor in view for ICP; the tag in view throughout (test_trajectory).
# Simulated camera-projector-depth rig (Azure-Kinect-like RGB-D camera + short-throw projector).
# A plain YAML document referenced by path (the node's ROS 2 parameter file points at it).
# Frames are optical (x right, y down, z forward); T_a_b maps frame-b coordinates into frame a.
# Poses: {translation_m, rotation_rpy_deg} with R = Rz(yaw) Ry(pitch) Rx(roll), degrees, or a
# look-at {eye_m, target_m, up}. Intrinsics in the OpenCV pixel convention. Units in key names.
seed: 42                      # drives image/depth noise and the random trajectory

# --- truth: what the simulator renders with --------------------------------------------------
rgb_camera: {width: 1280, height: 720, fx: 605.0, fy: 604.6, cx: 638.7, cy: 367.2, near_m: 0.1, far_m: 10.0}
depth_camera: {width: 640, height: 576, fx: 504.2, fy: 504.4, cx: 321.2, cy: 330.5, near_m: 0.5, far_m: 3.86}
# Short-throw: throw ratio 0.8 (fx = 0.8 * 1920); principal point low, the image is thrown upward.
projector: {width: 1920, height: 1080, fx: 1536.0, fy: 1536.0, cx: 960.0, cy: 880.0, near_m: 0.1, far_m: 10.0}
true_extrinsics:
  T_camera_projector: {translation_m: [0.015, 0.10, 0.01], rotation_rpy_deg: [-2.0, 0.8, 0.3]}
  T_camera_depth: {translation_m: [-0.032, -0.002, 0.004], rotation_rpy_deg: [-6.0, 0.0, 0.0]}

# --- what the pipeline is given (camera_info / tf_static); differs slightly from the truth ---
given_calibration:
  rgb_camera: {width: 1280, height: 720, fx: 605.0, fy: 604.6, cx: 638.7, cy: 367.2, near_m: 0.1, far_m: 10.0}
  depth_camera: {width: 640, height: 576, fx: 504.2, fy: 504.4, cx: 321.2, cy: 330.5, near_m: 0.5, far_m: 3.86}
  projector: {width: 1920, height: 1080, fx: 1536.0, fy: 1536.0, cx: 960.0, cy: 880.0, near_m: 0.1, far_m: 10.0}
  T_camera_projector: {translation_m: [0.015, 0.10, 0.01], rotation_rpy_deg: [-2.0, 0.8, 0.3]}
  T_camera_depth: {translation_m: [-0.032, -0.002, 0.004], rotation_rpy_deg: [-6.0, 0.0, 0.0]}

# camera pixel = clamp(exposure * albedo * (ambient + projector_brightness * projector_rgb))
lighting: {ambient: 0.35, projector_brightness: 0.8}
image_noise: {exposure: 1.0, blur_sigma_px: 0.5, gaussian_sigma: 2.0}   # sigma in grey levels
depth_noise: {sigma_a_m: 0.001, sigma_b_per_m: 0.0015}                  # sigma_z = a + b z^2
# Paper 4.3.2: the short-throw focal length drifts with distance; calibrated at 1 m.
projector_focal_change: {enabled: false, reference_distance_m: 1.0, relative_change_per_m: -0.02}

# --- robot base (REP 103 base_link: x forward, y left, z up) -----------------------------------
# The camera looks to the base's left and 25 deg down, 0.8 m above base_link (on the floor, z = 0)
# and 0.2 m left of the base's centre (its turn axis): it sees wall_a, wall_b and the floor, the
# three planes ICP needs (looking level it sees the walls only, and ICP refuses the view).
base:
  T_base_camera: {translation_m: [0.0, 0.2, 0.8], rotation_rpy_deg: [-115.0, 0.0, 0.0]}
odometry: {rate_hz: 100.0, linear_noise_mps: 0.01, angular_noise_deg_s: 0.5, scale_error: 0.01, yaw_drift_deg_s: 0.05}
imu: {rate_hz: 200.0, gyro_noise_deg_s: 0.1, accel_noise_mps2: 0.05, gyro_bias_deg_s: 0.05, accel_bias_mps2: 0.02}

trajectory:
  type: motion                # fixed | sweep | random | motion (only the selected block is required)
  anchor: base                # the trajectory moves base_link; camera = base * T_base_camera
  loop: false                 # hold the last pose (at rest) after the last segment
  motion:
    # base_link on the floor at (0.6, 1.2): x along wall_a towards wall_b (world -x), y towards
    # wall_a (world -y), z up: the camera at (0.6, 1.0, 0.8) looking at the tag.
    start: {translation_m: [0.6, 1.2, 0.0], rotation_rpy_deg: [0.0, 0.0, 180.0]}
    segments:
      - {kind: lateral, name: lateral_0.25, speed_mps: 0.25, accel_mps2: 1.0, travel_m: 0.6, repetitions: 2}  # 8.2 s
      - {kind: lateral, name: lateral_0.5, speed_mps: 0.5, accel_mps2: 1.0, travel_m: 0.6, repetitions: 3}    # 7.3 s
      - {kind: turn, name: turn_20, yaw_rate_deg_s: 20.0, yaw_accel_deg_s2: 40.0, yaw_span_deg: 15.0,
         repetitions: 2}                                                                                     # 6.5 s
      # Drives of 0.4 m towards wall_b and back: the camera's x within [0.2, 0.6] m.
      - {kind: stop_and_go, name: stop_and_go, speed_mps: 0.5, accel_mps2: 1.0, cruise_s: 0.3, stop_s: 0.8,
         repetitions: 4}                                                                                     # 8.4 s
