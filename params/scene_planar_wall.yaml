# Planar scene of the paper's experiments 1 and 3: a white wall with a poster of AprilTag 36h11
# ids 0-13, laid out exactly as params/tag_map_wall.yaml (what the pose estimator is given):
# 7 columns x 2 rows, 0.10 m tags (black-border edge), 0.15 m centre spacing, id = 7 * row +
# column, row 0 the upper one (y = +0.075), column 0 the leftmost (x = -0.45).
# world: x right along the wall, y up, z out of the wall towards the rig; the wall surface is
# z = 0, so every tag corner has Z = 0 (the paper's planar board frame). Units: metres.
# Plane axes: x_axis = texture right, y_axis = texture up; the front faces x_axis × y_axis.
# The A0 poster leaves white space above and below the tag rows for projected content.
name: planar_wall
planes:
  - name: wall
    centre_m: [0.0, 0.0, 0.0]
    x_axis: [1.0, 0.0, 0.0]
    y_axis: [0.0, 1.0, 0.0]
    size_m: [4.0, 2.6]
    albedo_rgb: [0.85, 0.85, 0.85]
  - name: floor
    centre_m: [0.0, -1.3, 1.5]
    x_axis: [1.0, 0.0, 0.0]
    y_axis: [0.0, 0.0, -1.0]
    size_m: [4.0, 3.0]
    albedo_rgb: [0.45, 0.42, 0.40]
  - name: poster              # A0 landscape sheet printed on the wall
    centre_m: [0.0, 0.0, 0.0]
    size_m: [1.189, 0.841]
    albedo_rgb: [0.95, 0.95, 0.95]
    decal_layer: 1
tags:
  family: tag36h11
  size_m: 0.10                # black-border edge (apriltag tag size)
  px_per_cell: 24
  decal_layer: 2
  items:                      # id = 7 * row + column
    - {id: 0, centre_m: [-0.450, 0.075, 0.0]}
    - {id: 1, centre_m: [-0.300, 0.075, 0.0]}
    - {id: 2, centre_m: [-0.150, 0.075, 0.0]}
    - {id: 3, centre_m: [0.000, 0.075, 0.0]}
    - {id: 4, centre_m: [0.150, 0.075, 0.0]}
    - {id: 5, centre_m: [0.300, 0.075, 0.0]}
    - {id: 6, centre_m: [0.450, 0.075, 0.0]}
    - {id: 7, centre_m: [-0.450, -0.075, 0.0]}
    - {id: 8, centre_m: [-0.300, -0.075, 0.0]}
    - {id: 9, centre_m: [-0.150, -0.075, 0.0]}
    - {id: 10, centre_m: [0.000, -0.075, 0.0]}
    - {id: 11, centre_m: [0.150, -0.075, 0.0]}
    - {id: 12, centre_m: [0.300, -0.075, 0.0]}
    - {id: 13, centre_m: [0.450, -0.075, 0.0]}
