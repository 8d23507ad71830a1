// SPDX-License-Identifier: Apache-2.0
// mpar_container: loads component libraries by class name and runs them in one process with
// intra-process delivery, like a ROS 2 component container.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "mpar/runtime/component_runner.hpp"

int main(int argc, char** argv) {
  try {
    std::vector<std::string> rest;
    const auto self = mpar::rt::NodeOptions::from_arguments(argc, argv, "mpar_container", &rest);
    std::vector<mpar::rt::ComponentSpec> specs;
    std::size_t threads = 2;
    for (std::size_t i = 0; i < rest.size(); ++i) {
      if (rest[i] == "--components" && i + 1 < rest.size()) {
        auto more = mpar::rt::load_component_specs(rest[++i]);
        specs.insert(specs.end(), more.begin(), more.end());
      } else if (rest[i] == "--threads" && i + 1 < rest.size()) {
        threads = static_cast<std::size_t>(std::stoul(rest[++i]));
      } else if (rest[i] == "--help" || rest[i] == "-h") {
        std::printf("usage: mpar_container [--threads N] --components SPEC.yaml [--ros-args -r __node:=name]\n");
        return 0;
      } else {
        std::fprintf(stderr, "mpar_container: unknown argument '%s' (see --help)\n", rest[i].c_str());
        return 2;
      }
    }
    if (specs.empty()) {
      std::fprintf(stderr, "mpar_container: no components given (use --components SPEC.yaml)\n");
      return 2;
    }
    return mpar::rt::run_components(specs, threads, self.name);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpar_container: %s\n", e.what());
    return 1;
  }
}
