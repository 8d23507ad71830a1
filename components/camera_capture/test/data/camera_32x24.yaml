# SPDX-License-Identifier: Apache-2.0
# A 32x24 camera for tests that build the capture node without a camera (frames/: one grey frame
# of that size), e.g. tests/params/test_parameter_changes.cpp.
image_width: 32
image_height: 24
camera_name: test_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [28.8, 0.0, 15.5, 0.0, 28.8, 11.5, 0.0, 0.0, 1.0]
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
  data: [28.8, 0.0, 15.5, 0.0, 0.0, 28.8, 11.5, 0.0, 0.0, 0.0, 1.0, 0.0]
