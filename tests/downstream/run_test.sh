#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# run_test.sh <mpar install prefix> <work dir>
# Builds tests/downstream (a package that uses the installed MPAR: find_package(mpar),
# mpar::runtime, the messages, mpar::conversions) with colcon against <prefix> only, then runs
# its pose_listener against MPAR's rt_test_talker node started from the same install. Passes when
# the listener received every numbered pose in order. DDS stays on loopback: the caller (ctest)
# sets ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and a domain of the test's own.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: run_test.sh <mpar install prefix> <work dir>" >&2
  exit 2
fi
prefix="$(cd "$1" 2>/dev/null && pwd)" || { echo "downstream: MPAR install prefix '$1' does not exist (run colcon build first)" >&2; exit 1; }
work="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
config="$prefix/share/mpar/cmake/mparConfig.cmake"
talker="$prefix/bin/rt_test_talker"
for f in "$config" "$talker"; do
  [ -e "$f" ] || { echo "downstream: $f is missing: the install at $prefix is older than this build (run colcon build, or cmake --install, first)" >&2; exit 1; }
done
if [ "${ROS_AUTOMATIC_DISCOVERY_RANGE:-}" != "LOCALHOST" ]; then
  echo "downstream: ROS_AUTOMATIC_DISCOVERY_RANGE must be LOCALHOST (loopback-only test)" >&2
  exit 1
fi

command -v colcon >/dev/null || { echo "downstream: colcon not found (.ci/install-deps installs it)" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
cd "$work"
# Only MPAR's install prefix is added: the package must build from what MPAR installs.
export CMAKE_PREFIX_PATH="$prefix${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
colcon --log-base "$work/log" build --base-paths "$here" --build-base "$work/build" --install-base "$work/install" \
  --event-handlers console_direct+ --cmake-args -DCMAKE_BUILD_TYPE=RelWithDebInfo

listener="$work/install/mpar_downstream_check/bin/pose_listener"
topic=/downstream_check/chatter
count=20
"$talker" --ros-args -r __ns:=/downstream_check -p count:=$count -p period_ms:=10 &
talker_pid=$!
trap 'kill "$talker_pid" 2>/dev/null || true; wait "$talker_pid" 2>/dev/null || true' EXIT
# 60 s is the failure deadline only; the poses arrive within a second or two of discovery.
"$listener" "$topic" "$count" 60
