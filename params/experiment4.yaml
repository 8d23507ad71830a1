# Parameters of the paper's experiment 4 measured by the camera (bringup/experiment4.launch.yaml,
# issue 14): the sim_corner pipeline (params/sim_corner.yaml) with projection_check between the
# projection and the projector, in dedicated mode, the dots of params/check/surfaces_corner.yaml
# on the floor and both walls mapped by ray cast from the ICP pose. The tag pose (planar_pose on the corner's one tag) initialises the ICP
# tracker, which registers every depth frame against the BIM model; projection_render renders
# the model's plan from the tracked projector pose. Relative paths: package share directory.
/**:
  ros__parameters:
    use_sim_time: true

sim_rig:
  ros__parameters:
    scene_file: params/scene_corner.yaml
    rig_file: params/sim_rig_corner.yaml
    mode: lockstep
    rate_hz: 15.0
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
    # Rendered at half resolution and upsampled to 1920x1080: with the detector and ICP on the
    # same 2 cores this keeps depth frame -> projector frame under 50 ms (full resolution: ~66 ms).
    textured_render_scale: 0.5
    max_pose_age_s: 0.2

projector_output:
  ros__parameters:
    sink: "null"

projection_evaluator:
  ros__parameters:
    scene_file: params/scene_corner.yaml
    bim_file: params/bim_corner.yaml
    # ICP tracking (what is projected) and the tag pose alone, side by side.
    tracking_topics: [pose/tracking, tag/pose/tracking]
    frames: 135
    png_every_n: 30
    # The sweep of params/sim_rig_corner.yaml: around the corner's bisector, up = z.
    bucket_target_m: [0.45, 0.45, 0.25]
    bucket_normal: [0.615457455, 0.615457455, 0.492365964]
    bucket_up: [0.0, 0.0, 1.0]

projection_check:
  ros__parameters:
    surfaces_file: params/check/surfaces_corner.yaml
    bim_file: params/bim_corner.yaml   # boxes and cylinders that hide a floor dot from the projector or the camera
    ground_truth: true          # the simulator's truth beside the camera's measurement (validation)
    schedule.mode: dedicated
