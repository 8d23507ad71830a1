# SPDX-License-Identifier: Apache-2.0
# The moving planar rig in real time (tests/benchmarks/motion_bench.cpp), on top of
# params/sim_motion.yaml:
#   mpar_launch bringup/sim_motion.launch.yaml overrides:=$PWD/params/overrides/sim_motion_realtime.yaml frames:=900
# (tests/params/test_shipped_params builds its nodes on params/sim_motion.yaml)
#   (an absolute path: a relative overrides file is opened from the working directory)
# Sim time runs with the wall clock, so the pipeline's own processing time counts (in lock-step it
# is modelled by processing_delay_s, which real time ignores): the projector frame counts as
# published when it arrives at the sim. In real time the sim publishes no /clock, so every node
# runs on the system clock. The camera's exposure, transfer delay, the projector's refresh and
# display lag stay as in sim_motion.yaml.
# The run's length is the launch argument `frames` (the sim's max_steps and the first evaluator's
# frames, set explicitly by the launch file, which a parameter file cannot override): 900 steps at
# 30 Hz cover the 30.4 s trajectory. When the camera runs slower than its rate (on the 2-core
# development machine real time reached 21-24 Hz) or a frame is dropped on the way, the evaluator
# never counts `frames` results: mpar_motion_bench then ends the run (SIGINT; the evaluators write
# their CSVs on exit) 1 s after the run's sim time.
/**:
  ros__parameters:
    use_sim_time: false

sim_rig:
  ros__parameters:
    mode: realtime
    # 3 sub-frames cost ~70 ms per step on the 2-core machine (components/sim_rig README, Cost):
    # one sub-frame (~25 ms) is what real time at 30 Hz can render.
    exposure_samples: 1
