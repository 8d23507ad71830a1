# Parameters of planar MPAR on the real rig (bringup/robot_planar.launch.yaml): a V4L2 camera,
# the projector as a full-screen window on its own screen, the wall tag poster.
# Relative paths are resolved against the package share directory. Replace the calibration
# files in params/calibration/ with those of your rig (ROS camera_info YAML for the camera and
# the projector; camera_projector_extrinsics.yaml for T_camera_projector).
# Wall time (use_sim_time defaults to false): no /**: section needed.

camera_capture:
  ros__parameters:
    # The defaults (components/camera_capture/README.md, Parameters) capture from V4L2 /dev/video0
    # (device:= of the launch file) at the calibration's resolution (camera.yaml: 1280x720), 30 fps, bgr8.
    # Most USB cameras deliver 720p at 30 fps only as MJPG (YUYV is limited by USB 2 bandwidth).
    fourcc: MJPG
    camera_info_file: params/calibration/camera.yaml
    report_period_s: 10.0

apriltag_detector:
  # Every parameter at its default: chosen on real photographs (what each trades:
  # components/apriltag_detector/README.md, Parameters).
  ros__parameters: {}

planar_pose:
  ros__parameters:
    extrinsics_file: params/calibration/camera_projector_extrinsics.yaml

projection_planar:
  ros__parameters:
    projector_info_file: params/calibration/projector.yaml

projection_check:
  ros__parameters:
    # The same calibration files as the pipeline; the marks (surfaces_file, tag_map_file) are the
    # defaults: the wall poster of params/tag_map_wall.yaml and its content area.
    projector_info_file: params/calibration/projector.yaml
    extrinsics_file: params/calibration/camera_projector_extrinsics.yaml
    run_label: robot
    # A projector shows a frame a frame or two after it is sent and a camera exposes across the
    # switch: frames stamped within 100 ms, and the first one after, are not taken as showing it.
    schedule.display_latency_s: 0.1
    schedule.settle_frames: 1

projector_output:
  ros__parameters:
    sink: window
    # Left of the projector's screen in the desktop (1920: right of a 1080p monitor); full screen
    # at the top (screen_y 0) is the default.
    screen_x: 1920
