# Parameters of bringup/record_sim_bag_corner.launch.yaml: the simulated corner rig
# (params/sim_rig_corner_bag.yaml) stepping 5 frames per sim second, the non-planar pipeline
# (tag pose -> ICP tracker -> rendered projection) in lock-step with it, and a recorder of the
# sensor topics, the depth points and the ground truth. Relative paths: package share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
    scene_file: params/scene_corner.yaml
    rig_file: params/sim_rig_corner_bag.yaml
    mode: lockstep
    rate_hz: 5.0
    lockstep_timeout_s: 1.0

apriltag_detector:
  ros__parameters:
    # Tuned to the simulator's rendered views (every tag >= 22 px, synthetic noise): decimate 2 with
    # blur finds all of them fastest (bench_apriltag_detector_sweep). It misses most small tags in
    # real photographs: real cameras use the detector's defaults (params/robot_planar.yaml).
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
    # A frame every 0.2 s of sim time.
    max_pose_age_s: 0.3

recorder:
  ros__parameters:
    # As params/record_sim_bag.yaml, plus the depth points the ICP tracker registers.
    topics: [camera/image_raw, camera/camera_info, camera/depth/points, projector/camera_info, tf_static, tf,
             ground_truth/projector/camera_info, pose/tracking, /clock]
    compression_level: 19
    stop_topic: camera/image_raw
    stop_count: 6  # the launch file's frames argument overrides it
