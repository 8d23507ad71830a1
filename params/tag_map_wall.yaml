# Wall poster of the planar experiments (paper exp. 1 and 3): AprilTag 36h11 ids 0-13.
# World frame = wall board frame: the wall is the plane z = 0, x to the right and y up as seen
# from in front of the wall, z out of the wall towards the camera. Origin = centre of the grid.
# 7 columns x 2 rows, tag edge (black border square) 0.10 m, centre-to-centre spacing 0.15 m.
# id = 7 * row + column; row 0 is the upper row (y = +0.075), row 1 the lower (y = -0.075);
# column 0 is the leftmost (x = -0.45). Each tag's frame is x right, y up, z out of the wall,
# so orientation is the identity and the tag's corners are (apriltag order)
#   bottom-left (cx-0.05, cy-0.05, 0), bottom-right (cx+0.05, cy-0.05, 0),
#   top-right (cx+0.05, cy+0.05, 0), top-left (cx-0.05, cy+0.05, 0).
tag_map:
  name: wall_poster
  family: tag36h11
  frame_id: world
  tags:
    - {id: 0, size_m: 0.10, position_m: [-0.450, 0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 1, size_m: 0.10, position_m: [-0.300, 0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 2, size_m: 0.10, position_m: [-0.150, 0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 3, size_m: 0.10, position_m: [0.000, 0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 4, size_m: 0.10, position_m: [0.150, 0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 5, size_m: 0.10, position_m: [0.300, 0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 6, size_m: 0.10, position_m: [0.450, 0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 7, size_m: 0.10, position_m: [-0.450, -0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 8, size_m: 0.10, position_m: [-0.300, -0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 9, size_m: 0.10, position_m: [-0.150, -0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 10, size_m: 0.10, position_m: [0.000, -0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 11, size_m: 0.10, position_m: [0.150, -0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 12, size_m: 0.10, position_m: [0.300, -0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
    - {id: 13, size_m: 0.10, position_m: [0.450, -0.075, 0.0], orientation_xyzw: [0.0, 0.0, 0.0, 1.0]}
