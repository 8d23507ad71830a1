// SPDX-License-Identifier: Apache-2.0
// The standalone executable of one component: the same library a container loads, run alone.
// Built once per component with MPAR_COMPONENT_CLASS and MPAR_COMPONENT_DEFAULT_NAME defined.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "mpar/runtime/component_runner.hpp"

int main(int argc, char** argv) {
  try {
    mpar::rt::ComponentSpec spec;
    spec.plugin = MPAR_COMPONENT_CLASS;
    std::vector<std::string> rest;
    spec.options = mpar::rt::NodeOptions::from_arguments(argc, argv, MPAR_COMPONENT_DEFAULT_NAME, &rest);
    std::size_t threads = 1;
    for (std::size_t i = 0; i < rest.size(); ++i) {
      if (rest[i] == "--threads" && i + 1 < rest.size()) {
        threads = static_cast<std::size_t>(std::stoul(rest[++i]));
      } else {
        std::fprintf(stderr, "%s: unknown argument '%s' (usage: [--threads N] [--ros-args ...])\n",
                     MPAR_COMPONENT_DEFAULT_NAME, rest[i].c_str());
        return 2;
      }
    }
    return mpar::rt::run_components({spec}, threads, MPAR_COMPONENT_DEFAULT_NAME);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", MPAR_COMPONENT_DEFAULT_NAME, e.what());
    return 1;
  }
}
