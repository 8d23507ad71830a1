# SPDX-License-Identifier: Apache-2.0
# Verification marks of the corner (the paper's experiment 4, params/scene_corner.yaml): world
# origin at the corner on the floor, x along wall_a, y along wall_b, z up. Each piece is mapped by
# ray cast: the tracked (ICP) camera pose's ray through the dot meets the piece's as-planned plane,
# as the paper took each plane's points to it. The surface frames are the scene's plane axes
# (x = texture right, y = texture up, z = the front normal). The dot areas keep clear of the boxes,
# the cylinders and the tag (a dot on a box would be measured on the floor plane: wrong).
surfaces:
  - name: floor                 # z = 0, faces +z; near the corner: the projector throws upward, so the floor it reaches
                                # is the strip in front of the walls, clear of box_large (x 0.2-0.5, y 0.33-0.57)
    mapping: ray_cast
    T_world_surface: {translation_m: [0.0, 0.0, 0.0], rotation_rpy_deg: [0.0, 0.0, 0.0]}
    dots: {rows: 2, cols: 2, origin_x_m: 0.12, origin_y_m: 0.12, width_m: 0.14, height_m: 0.14, mark_radius_mm: 6.0}
  - name: wall_a                # y = 0, faces +y: x_s = -x, y_s = z; below the tag (z 0.64-0.76)
    mapping: ray_cast
    T_world_surface: {translation_m: [0.0, 0.0, 0.0], rotation_rpy_deg: [90.0, 0.0, 180.0]}
    dots: {rows: 2, cols: 3, origin_x_m: -0.50, origin_y_m: 0.30, width_m: 0.30, height_m: 0.20, mark_radius_mm: 6.0}
  - name: wall_b                # x = 0, faces +x: x_s = y, y_s = z
    mapping: ray_cast
    T_world_surface: {translation_m: [0.0, 0.0, 0.0], rotation_rpy_deg: [90.0, 0.0, 90.0]}
    dots: {rows: 2, cols: 3, origin_x_m: 0.20, origin_y_m: 0.30, width_m: 0.30, height_m: 0.20, mark_radius_mm: 6.0}
