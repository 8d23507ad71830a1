// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpar::launch {

class LaunchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One process the launcher starts: a standalone component or a container.
struct ProcessSpec {
  std::string label;
  std::vector<std::string> argv;
  bool respawn = false;
  double respawn_delay_s = 1.0;
  /// `on_exit: shutdown`: when this process ends, everything stops (exit code 0 if it ended
  /// with 0), as ROS 2's OnProcessExit/Shutdown does.
  bool shutdown_on_exit = false;
  /// For containers: the component spec file the launcher writes before starting it.
  std::string spec_path;
  std::string spec_content;
  /// The launch file and entry the process's parameter values come from ("f.launch.yaml:
  /// launch[2].node"); the process gets it in MPAR_LAUNCH_PARAMETER_SOURCE, so that a value
  /// the node refuses is reported against the launch file instead of "command line".
  std::string parameter_source;
};

struct LaunchPlan {
  std::vector<ProcessSpec> processes;
  std::map<std::string, std::string> args;  ///< resolved launch arguments
};

struct LaunchEnvironment {
  std::string bin_dir;      ///< where executables of package 'mpar' live
  std::string share_dir;    ///< $(find-pkg-share mpar)
  std::string scratch_dir;  ///< where container spec files are written
};

/// Reads a bringup YAML in the spirit of ROS 2 YAML launch files: a `launch` list of `arg`,
/// `node` and `node_container` (with `composable_node`) entries; `param` (from a file or
/// name/value), `remap`, `namespace`, `respawn`; substitutions $(var x), $(env X [default]),
/// $(find-pkg-share mpar), $(dirname). Throws LaunchError naming the file and the entry.
LaunchPlan load_launch_file(const std::string& path, const std::map<std::string, std::string>& cli_args,
                            const LaunchEnvironment& env);

}  // namespace mpar::launch
