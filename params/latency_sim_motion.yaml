# SPDX-License-Identifier: Apache-2.0
# Written by: mpar_launch bringup/sim_latency.launch.yaml params:=params/sim_motion.yaml
#   overrides:=params/sim_motion_latency.yaml flips:=80 output_file:=params/latency_sim_motion.yaml
# Projector latency measured by latency_calibration: publish -> first photon, seconds.
publish_to_photon_s: 0.0413732398
std_s: 0.00687073817
min_s: 0.0294802701
max_s: 0.0519816139
sample_mean_s: 0.0413732398
refresh_period_s: .nan
display_lag_s: .nan
resolution_s: 0.00163565444
sub_frame: true
flips_used: 80
flips_seen: 80
flips_published: 80
dark_grey: 59.0096683
bright_grey: 105.641322
outcome: ok
detail: ""
date: "2026-12-18T19:21:38Z"
