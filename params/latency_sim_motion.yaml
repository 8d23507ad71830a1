# SPDX-License-Identifier: Apache-2.0
# Written by: mpar_launch bringup/sim_latency.launch.yaml params:=params/sim_motion.yaml
#   overrides:=params/sim_motion_latency.yaml flips:=40 output_file:=params/latency_sim_motion.yaml
# (the time line modelled there: 15 ms pipeline + 9.33 ms to the next 60 Hz refresh + 33.33 ms lag = 57.67 ms)
# Projector latency measured by latency_calibration: publish -> first photon, seconds.
publish_to_photon_s: 0.0576664498
std_s: 1.59493834e-05
min_s: 0.0576461317
max_s: 0.0576873899
sample_mean_s: 0.0576664498
refresh_period_s: .nan
display_lag_s: .nan
resolution_s: 0.000126868083
sub_frame: true
flips_used: 40
flips_seen: 40
flips_published: 40
dark_grey: 60.7248148
bright_grey: 105.641915
outcome: ok
detail: ""
date: "2026-12-18T19:41:38Z"
