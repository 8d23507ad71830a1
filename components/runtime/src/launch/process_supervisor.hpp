// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "launch/launch_file.hpp"

namespace mpar::launch {

/// Starts the processes of a plan, forwards SIGINT/SIGTERM to them, respawns those that ask for
/// it, and stops everything when one fails. Returns the launcher's exit code: 0 after a clean
/// shutdown or when every process ended with 0, 1 as soon as a process (that is not respawned)
/// exits non-zero or dies of a signal.
int supervise(const LaunchPlan& plan, double stop_timeout_s);

}  // namespace mpar::launch
