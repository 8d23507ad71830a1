# RGB camera of the rig (ROS camera_info YAML), 1280x720, OpenCV pixel-centre convention.
# Values = the calibration params/sim_rig.yaml says the pipeline is given (given_calibration.
# rgb_camera, as of 2026-12-13); the simulated camera is an ideal pinhole, so distortion is zero.
# A real camera's calibration replaces this file.
image_width: 1280
image_height: 720
camera_name: rig_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [606.1, 0.0, 639.4, 0.0, 605.5, 366.8, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [606.1, 0.0, 639.4, 0.0, 0.0, 605.5, 366.8, 0.0, 0.0, 0.0, 1.0, 0.0]
