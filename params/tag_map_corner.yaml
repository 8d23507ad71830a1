# The AprilTag of the corner scene (params/scene_corner.yaml): tag36h11 id 0 on wall_a (the
# plane y = 0, facing +y), black-border edge 0.12 m. World frame of the corner scene: origin at
# the floor corner, x along wall_a, y along wall_b, z up. The tag's x axis is -x of the world,
# its y axis +z, so its z axis (out of the wall) is +y: a 180 degree turn about (0, 1, 1)/sqrt 2.
tag_map:
  name: corner_tag
  family: tag36h11
  frame_id: world
  tags:
    - {id: 0, size_m: 0.12, position_m: [0.6, 0.0, 0.7], orientation_xyzw: [0.0, 0.70710678, 0.70710678, 0.0]}
