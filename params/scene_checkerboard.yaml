# Calibration target: a 10 x 7 checkerboard (9 x 6 inner corners, 40 mm squares) on a wall.
# world: x right along the wall, y up, z out of the wall; the wall surface is z = 0. Units: metres.
# Inner corners: row-major from the top-left inner corner (checkerboard_inner_corners()).
name: checkerboard
planes:
  - name: wall
    centre_m: [0.0, 0.0, 0.0]
    size_m: [4.0, 2.6]
    albedo_rgb: [0.85, 0.85, 0.85]
checkerboards:
  - name: board
    centre_m: [0.0, 0.0, 0.0]
    x_axis: [1.0, 0.0, 0.0]
    y_axis: [0.0, 1.0, 0.0]
    squares_x: 10
    squares_y: 7
    square_size_m: 0.04
    margin_m: 0.04
    px_per_square: 64
    decal_layer: 1
