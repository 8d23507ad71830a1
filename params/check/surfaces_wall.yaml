# SPDX-License-Identifier: Apache-2.0
# Verification marks of the planar experiments (issue 14) on the wall of params/tag_map_wall.yaml:
# world = the wall's board frame (z = 0 on the wall, x right, y up). The marks sit in the content
# area (|x| <= 0.45, 0.15 <= y <= 0.36), clear of the tag strip (|y| <= 0.125) so the physical
# tags stay readable: two rows of 7 dots along its top and bottom edge and, between them, the
# paper's projected AprilTag (36h11 id 20, not on the poster) with a lit quiet zone of one cell.
# The dots keep >= 5 cm from the tag's lit square: 21 camera px at 1.4 m, more than the search
# window's half side (15 px), so no dot's window sees the tag.
surfaces:
  - name: wall
    mapping: homography
    dots: {rows: 2, cols: 7, origin_x_m: -0.42, origin_y_m: 0.155, width_m: 0.84, height_m: 0.205, mark_radius_mm: 6.0, intensity: 160}
    projected_tag: {id: 20, centre_x_m: 0.0, centre_y_m: 0.255, edge_m: 0.08, quiet_zone_cells: 1, intensity: 160}
