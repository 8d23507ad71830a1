# SPDX-License-Identifier: Apache-2.0
# The latency calibration of the moving rig's time model (params/sim_motion.yaml), on top of it:
#   mpar_launch bringup/sim_latency.launch.yaml params:=params/sim_motion.yaml \
#     overrides:=params/sim_motion_latency.yaml flips:=40 output_file:=params/latency_sim_motion.yaml
# The time line is sim_motion.yaml's, camera locked to the refresh: every flip's first light lands
# in the middle of an 8 ms exposure, whose changed fraction times it. 8 sub-frames (instead of the
# 3 the motion runs render for the blur) resolve that fraction in 1 ms steps.
sim_rig:
  ros__parameters:
    exposure_samples: 8

latency_calibration:
  ros__parameters:
    publish_dither_s: 0.0       # lock-step: the sim models the publish moment
    camera_exposure_s: 0.008    # the sim's (params/sim_motion.yaml)
