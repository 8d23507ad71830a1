# The same corner pipeline as sim_corner.launch.yaml, one process per component (DDS between them).
launch:
  - arg: {name: ns, default: /mpar}
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_corner.yaml}
  - arg: {name: mode, default: textured}
  - arg: {name: frames, default: "135"}
  - arg: {name: output_dir, default: mpar_corner_output}
  - arg: {name: rig_file, default: params/sim_rig_corner.yaml}
  - node:
      pkg: mpar
      exec: sim_rig
      name: sim_rig
      namespace: $(var ns)
      param: [{from: $(var params)}, {name: rig_file, value: $(var rig_file)}]
  - node: {pkg: mpar, exec: apriltag_detector, name: apriltag_detector, namespace: $(var ns), param: [{from: $(var params)}]}
  - node:
      pkg: mpar
      exec: planar_pose
      name: planar_pose
      namespace: $(var ns)
      param: [{from: $(var params)}]
      remap:
        - {from: pose/tracking, to: tag/pose/tracking}
        - {from: pose/camera, to: tag/pose/camera}
        - {from: tf, to: tag/tf}
  - node: {pkg: mpar, exec: icp_tracker, name: icp_tracker, namespace: $(var ns), param: [{from: $(var params)}]}
  - node:
      pkg: mpar
      exec: projection_render
      name: projection_render
      namespace: $(var ns)
      param: [{from: $(var params)}, {name: mode, value: $(var mode)}]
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
