# Projector of the rig as an inverse pinhole camera (ROS camera_info YAML), 1920x1080, OpenCV
# pixel-centre convention. Short throw (fx = 0.8 * 1920) with the principal point low (cy = 882):
# the image is thrown upwards. Values = params/sim_rig.yaml given_calibration.projector
# (as of 2026-12-13). No lens distortion modelled.
image_width: 1920
image_height: 1080
camera_name: rig_projector
camera_matrix:
  rows: 3
  cols: 3
  data: [1531.0, 0.0, 958.5, 0.0, 1532.0, 882.0, 0.0, 0.0, 1.0]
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
  data: [1531.0, 0.0, 958.5, 0.0, 0.0, 1532.0, 882.0, 0.0, 0.0, 0.0, 1.0, 0.0]
