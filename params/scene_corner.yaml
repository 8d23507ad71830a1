# Piece-wise planar scene of the paper's experiments 2 and 4: three mutually perpendicular planes
# (floor and two walls) with boxes and cylinders on the floor and one AprilTag on a wall.
# world: origin at the corner on the floor, x along wall_a, y along wall_b, z up. Units: metres.
# Plane axes: x_axis = texture right, y_axis = texture up; the front faces x_axis × y_axis.
name: corner
planes:
  - name: floor               # z = 0, faces +z
    centre_m: [0.75, 0.75, 0.0]
    x_axis: [1.0, 0.0, 0.0]
    y_axis: [0.0, 1.0, 0.0]
    size_m: [1.5, 1.5]
    albedo_rgb: [0.55, 0.55, 0.52]
  - name: wall_a              # y = 0, faces +y
    centre_m: [0.75, 0.0, 0.6]
    x_axis: [-1.0, 0.0, 0.0]
    y_axis: [0.0, 0.0, 1.0]
    size_m: [1.5, 1.2]
    albedo_rgb: [0.85, 0.85, 0.85]
  - name: wall_b              # x = 0, faces +x
    centre_m: [0.0, 0.75, 0.6]
    x_axis: [0.0, 1.0, 0.0]
    y_axis: [0.0, 0.0, 1.0]
    size_m: [1.5, 1.2]
    albedo_rgb: [0.8, 0.82, 0.85]
boxes:
  - name: box_large
    centre_m: [0.35, 0.45, 0.1]
    size_m: [0.3, 0.2, 0.2]
    rotation_rpy_deg: [0.0, 0.0, 20.0]
    albedo_rgb: [0.7, 0.55, 0.35]
  - name: box_small
    centre_m: [0.75, 0.3, 0.06]
    size_m: [0.12, 0.12, 0.12]
    rotation_rpy_deg: [0.0, 0.0, -35.0]
    albedo_rgb: [0.35, 0.5, 0.7]
cylinders:
  - name: cylinder_tall
    base_centre_m: [0.3, 0.85, 0.0]
    axis: [0.0, 0.0, 1.0]
    radius_m: 0.06
    height_m: 0.35
    albedo_rgb: [0.75, 0.75, 0.7]
  - name: cylinder_short
    base_centre_m: [0.9, 0.7, 0.0]
    axis: [0.0, 0.0, 1.0]
    radius_m: 0.09
    height_m: 0.15
    albedo_rgb: [0.6, 0.7, 0.6]
tags:
  family: tag36h11
  size_m: 0.12
  px_per_cell: 24
  decal_layer: 1
  items:
    - {id: 0, centre_m: [0.6, 0.0, 0.7], x_axis: [-1.0, 0.0, 0.0], y_axis: [0.0, 0.0, 1.0]}
