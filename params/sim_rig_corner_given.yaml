# Simulated rig of the corner (experiment 4) with a GIVEN calibration off the truth as in
# sim_rig_experiment3_given.yaml: projector focal length +1 % (1536 -> 1551.36), T_camera_projector
# translated by 2 mm (x) and turned by 0.3 deg (yaw). The simulator renders with the truth.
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
  projector: {width: 1920, height: 1080, fx: 1551.36, fy: 1551.36, cx: 960.0, cy: 880.0, near_m: 0.1, far_m: 10.0}
  T_camera_projector: {translation_m: [0.017, 0.10, 0.01], rotation_rpy_deg: [-2.0, 0.8, 0.6]}
  T_camera_depth: {translation_m: [-0.032, -0.002, 0.004], rotation_rpy_deg: [-6.0, 0.0, 0.0]}

# camera pixel = clamp(exposure * albedo * (ambient + projector_brightness * projector_rgb))
lighting: {ambient: 0.35, projector_brightness: 0.8}
image_noise: {exposure: 1.0, blur_sigma_px: 0.5, gaussian_sigma: 2.0}   # sigma in grey levels
depth_noise: {sigma_a_m: 0.001, sigma_b_per_m: 0.0015}                  # sigma_z = a + b z^2
# Paper 4.3.2: the short-throw focal length drifts with distance; calibrated at 1 m.
projector_focal_change: {enabled: false, reference_distance_m: 1.0, relative_change_per_m: -0.02}

trajectory:
  type: sweep                 # fixed | sweep | random (only the selected block is required)
  anchor: projector           # the frame the trajectory moves (camera | projector)
  loop: false
  sweep:                      # experiment 4: 3 distances x 3 angles around the corner's bisector
    target_m: [0.45, 0.45, 0.25]
    surface_normal: [0.615457455, 0.615457455, 0.492365964]
    up: [0.0, 0.0, 1.0]
    distances_m: [0.9, 1.0, 1.1]
    angles_deg: [-30.0, 0.0, 30.0]
    dwell_s: 1.0
  fixed:
    dwell_s: 2.0
    poses:
      - {eye_m: [1.1, 1.1, 0.9], target_m: [0.45, 0.45, 0.35], up: [0.0, 0.0, 1.0]}
  random:
    centre: {eye_m: [1.1, 1.1, 0.9], target_m: [0.45, 0.45, 0.35], up: [0.0, 0.0, 1.0]}
    amplitude_m: [0.1, 0.1, 0.05]
    amplitude_deg: [3.0, 5.0, 2.0]
    period_min_s: 4.0
    period_max_s: 15.0
    components: 3
