#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Regenerates the experiment-3 report figures the README shows (docs/figures/experiment3_*.svg):
# three runs of bringup/experiment3.launch.yaml on the simulated rig (the true calibration; the
# given one, off by 1 % projector focal length, 2 mm and 0.3 deg; the given one with the
# closed-loop correction), then one report of the three CSVs side by side.
#   bash docs/figures/regenerate_experiment3.sh [prefix with bin/ and share/mpar/: install/mpar (default) or build/mpar]
# Loopback-only DDS discovery, a domain of its own. About 2 minutes on 2 cores.
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
prefix="${1:-$repo/install/mpar}"
out="$(mktemp -d)"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_LOCALHOST_ONLY=1 ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-87}"
launch="$prefix/bin/mpar_launch"
export MPAR_SHARE_DIR="$prefix/share/mpar"
bringup="$prefix/share/mpar/bringup/experiment3.launch.yaml"
[ -f "$bringup" ] || bringup="$repo/bringup/experiment3.launch.yaml"
given=params/sim_rig_experiment3_given.yaml
echo "runs in $out"
"$launch" "$bringup" output_dir:="$out/true" run_label:=true_calibration > "$out/true.log" 2>&1
"$launch" "$bringup" output_dir:="$out/given" rig_file:=$given run_label:=given > "$out/given.log" 2>&1
"$launch" "$bringup" output_dir:="$out/corrected" rig_file:=$given run_label:=given+correction correction:=true \
  > "$out/corrected.log" 2>&1
"$prefix/bin/mpar_projection_report" --out "$out/report" "$out/true/projection_check.csv" \
  "$out/given/projection_check.csv" "$out/corrected/projection_check.csv"
for f in box_distance box_angle timeline; do cp "$out/report/$f.svg" "$repo/docs/figures/experiment3_$f.svg"; done
cp "$out/report/summary.csv" "$repo/docs/figures/experiment3_summary.csv"
echo "report: $out/report/index.html; figures copied to docs/figures/"
