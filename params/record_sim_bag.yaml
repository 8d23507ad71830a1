# Parameters of bringup/record_sim_bag.launch.yaml: the simulated rig stepping 5 frames per sim
# second (one sweep position per frame with the experiment-3 rig), the planar pipeline, and a
# recorder of the sensor topics and ground truth. Relative paths: package share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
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
  ros__parameters: {}  # every parameter at its default (component README, Parameters)

projection_planar:
  ros__parameters:
    max_pose_age_s: 0.3

recorder:
  ros__parameters:
    # Sensor topics as a hardware rig publishes them, the simulator's ground truth (tf *_gt
    # frames, true projector intrinsics), the pipeline's pose for reference, and the sim's own
    # /clock (played back as recorded, so replayed nodes see the time the rig had).
    topics: [camera/image_raw, camera/camera_info, camera/depth/points, projector/camera_info, tf_static, tf,
             ground_truth/projector/camera_info, pose/tracking, /clock]
    compression_level: 9
    stop_topic: camera/image_raw
    stop_count: 8  # the launch file's frames argument overrides it
