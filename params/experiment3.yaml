# Parameters of the paper's experiment 3 measured by the camera (bringup/experiment3.launch.yaml,
# issue 14): the sim_planar pipeline (params/sim_planar.yaml) with projection_check between the
# projection and the projector, by default in dedicated mode: every frame pair is a check (dark
# reference, then the marks), so each 0.2 s dwell of the sweep gives two or three checks.
# Relative paths are resolved against the package share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
    rig_file: params/sim_rig_experiment3.yaml  # sim_planar.launch.yaml's rig_file:= argument sets it
    mode: lockstep
    lockstep_timeout_s: 1.0
    publish_depth: false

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

planar_pose_homography:
  ros__parameters:
    method: homography

projection_planar:
  ros__parameters: {}  # every parameter at its default (component README, Parameters)

projector_output:
  ros__parameters:
    sink: "null"

projection_evaluator:
  ros__parameters:
    # scene_file and content_file: the planar wall and its content (the defaults).
    tracking_topics: [pose/tracking, homography/pose/tracking]
    frames: 324
    png_every_n: 100

projection_check:
  ros__parameters:
    ground_truth: true          # the simulator's truth beside the camera's measurement (validation)
    schedule.mode: dedicated    # the launch file's check_mode:= sets it
