# The planar pipeline, one process per component, for mpar_planar_pipeline_bench --processes.
launch:
  - arg: {name: params, default: $(find-pkg-share mpar)/params/sim_planar.yaml}
  - node: {pkg: mpar, exec: apriltag_detector, name: apriltag_detector, namespace: /bench, param: [{from: $(var params)}, {name: use_sim_time, value: false}]}
  - node: {pkg: mpar, exec: planar_pose, name: planar_pose, namespace: /bench, param: [{from: $(var params)}, {name: use_sim_time, value: false}]}
  - node: {pkg: mpar, exec: projection_planar, name: projection_planar, namespace: /bench, param: [{from: $(var params)}, {name: use_sim_time, value: false}]}
