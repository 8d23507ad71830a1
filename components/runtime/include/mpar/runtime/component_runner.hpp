// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mpar/runtime/node.hpp"

namespace mpar::rt {

struct ComponentSpec {
  std::string plugin;  ///< registered class name, e.g. "mpar::sim_rig::SimRigComponent"
  NodeOptions options;
};

/// Reads a container spec file: `components: [{plugin, name, namespace, parameter_files: [...],
/// parameters: {name: yaml-text}, remaps: {from: to}}]`. Throws std::runtime_error naming the
/// file and the entry.
std::vector<ComponentSpec> load_component_specs(const std::string& path);

/// Loads, constructs and checks the parameters of every component, then spins them on one
/// executor with intra-process delivery until SIGINT/SIGTERM. Returns the process exit code:
/// non-zero at once, with the component's message on stderr, if any component fails to load
/// or configure.
int run_components(const std::vector<ComponentSpec>& specs, std::size_t threads, const std::string& process_name);

}  // namespace mpar::rt
