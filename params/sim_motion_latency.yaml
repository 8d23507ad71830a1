# SPDX-License-Identifier: Apache-2.0
# The latency calibration of the moving rig's time model (params/sim_motion.yaml), on top of it:
#   mpar_launch bringup/sim_latency.launch.yaml params:=params/sim_motion.yaml \
#     overrides:=params/sim_motion_latency.yaml flips:=80 output_file:=params/latency_sim_motion.yaml
# The pipeline's time line (transfer, modelled processing, 60 Hz refresh, display lag) stays as in
# sim_motion.yaml; only the camera is set up for timing, as one would on the rig:
# - in sim_motion.yaml the 30 Hz camera is locked to the 60 Hz projector, so every flip would land
#   at the same refresh phase, between two 8 ms exposures, where no frame sees the change
#   partially; a 29 Hz camera sweeps the phases, as an unsynchronised camera does on hardware, so
#   the calibration measures the display latency averaged over the refresh phase (what a pipeline
#   not synchronised to the refresh sees on average);
# - a 16 ms exposure in 8 sub-frames times a change inside an exposure in 2 ms steps (the
#   changed fraction of the frame); changes between exposures bound the onset, and the refresh
#   lattice fitted to all of them gives the latency (latency_calibration's README).
sim_rig:
  ros__parameters:
    rate_hz: 29.0
    camera_exposure_s: 0.016
    exposure_samples: 8

latency_calibration:
  ros__parameters:
    publish_dither_s: 0.0       # lock-step: the sim models the publish moment
    camera_exposure_s: 0.016    # the sim's, above
    onset_tolerance_s: 0.0015   # the 2 ms sub-frame steps
