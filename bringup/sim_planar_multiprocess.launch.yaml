# The same planar pipeline as sim_planar.launch.yaml, one process per component (DDS between them).
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_planar.yaml}
  - arg: {name: frames, default: "324"}
  - arg: {name: output_dir, default: mpar_demo_output}
  - arg: {name: occlusion_intervals_s, default: "[]", description: "sim-time [start, end] pairs in which the tags are covered"}
  - node:
      pkg: mpar
      exec: sim_rig
      name: sim_rig
      namespace: $(var ns)
      param: [{from: $(var params)}, {name: occlusion_intervals_s, value: $(var occlusion_intervals_s)}]
  - node: {pkg: mpar, exec: apriltag_detector, name: apriltag_detector, namespace: $(var ns), param: [{from: $(var params)}]}
  - node: {pkg: mpar, exec: planar_pose, name: planar_pose, namespace: $(var ns), param: [{from: $(var params)}]}
  - node:
      pkg: mpar
      exec: planar_pose
      name: planar_pose_homography
      namespace: $(var ns)
      param: [{from: $(var params)}]
      remap:
        - {from: pose/tracking, to: homography/pose/tracking}
        - {from: pose/camera, to: homography/pose/camera}
        - {from: tf, to: homography/tf}
  - node: {pkg: mpar, exec: projection_planar, name: projection_planar, namespace: $(var ns), param: [{from: $(var params)}]}
  - node: {pkg: mpar, exec: projector_output, name: projector_output, namespace: $(var ns), param: [{from: $(var params)}]}
  - node:
      pkg: mpar
      exec: projection_evaluator
      name: projection_evaluator
      on_exit: shutdown
      namespace: $(var ns)
      param:
        - {from: $(var params)}
        - {name: frames, value: $(var frames)}
        - {name: output_dir, value: $(var output_dir)}
        - {name: csv_file, value: $(var output_dir)/projection_error.csv}
