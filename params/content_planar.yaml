# BIM content for the wall scene (params/tag_map_wall.yaml): images pinned to the wall plane z = 0
# of `world` (x right, y up, z out of the wall; origin at the centre of the tag grid). Corners are
# the image's top-left, top-right, bottom-right, bottom-left outer edges, in metres. Items keep
# clear of the tag strip (|x| <= 0.5, |y| <= 0.125) so projected light does not wash out the tags.
# The rig's short-throw projector throws upwards (cy = 882 of 1080), so the content sits above
# the strip, within |x| <= 0.45, 0.15 <= y <= 0.36: covered head-on from 0.9 to 1.4 m and at
# -40..+40 deg from 1.2 m, with the camera or the projector aimed at the grid centre (checked by
# test_projection_planar).
content:
  frame_id: world
  items:
    - name: door_d101
      image: content/door_plan.png           # 240 x 300 px
      corners_world_m: [[-0.052, 0.36, 0.0], [0.052, 0.36, 0.0], [0.052, 0.23, 0.0], [-0.052, 0.23, 0.0]]
    - name: outlet_checker
      pattern: {type: checkerboard, width_px: 300, height_px: 80, cell_px: 20,
                color_bgr: [255, 255, 255], background_bgr: [0, 0, 0]}
      corners_world_m: [[-0.45, 0.23, 0.0], [-0.15, 0.23, 0.0], [-0.15, 0.15, 0.0], [-0.45, 0.15, 0.0]]
    - name: pipe_route_grid
      pattern: {type: grid, width_px: 380, height_px: 80, cell_px: 20, line_px: 3,
                color_bgr: [0, 255, 0], background_bgr: [0, 0, 0]}
      corners_world_m: [[0.07, 0.23, 0.0], [0.45, 0.23, 0.0], [0.45, 0.15, 0.0], [0.07, 0.15, 0.0]]
    - name: zone_label
      pattern: {type: label, width_px: 400, height_px: 100, line_px: 3, text: "MEP ZONE B2",
                color_bgr: [0, 200, 255], background_bgr: [0, 0, 0]}
      corners_world_m: [[0.12, 0.36, 0.0], [0.40, 0.36, 0.0], [0.40, 0.29, 0.0], [0.12, 0.29, 0.0]]
