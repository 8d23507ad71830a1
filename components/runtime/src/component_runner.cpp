// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/component_runner.hpp"

#include <cstdio>
#include <exception>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "mpar/runtime/component.hpp"
#include "mpar/runtime/executor.hpp"

namespace mpar::rt {

std::vector<ComponentSpec> load_component_specs(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": cannot read component spec: " + e.what());
  }
  std::vector<ComponentSpec> out;
  const YAML::Node list = root["components"];
  if (!list || !list.IsSequence()) throw std::runtime_error(path + ": 'components' must be a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node c = list[i];
    const std::string where = path + ": components[" + std::to_string(i) + "]";
    if (!c["plugin"]) throw std::runtime_error(where + ": 'plugin' is required");
    ComponentSpec s;
    s.plugin = c["plugin"].as<std::string>();
    s.options.name = c["name"] ? c["name"].as<std::string>() : "";
    if (c["namespace"]) s.options.namespace_ = c["namespace"].as<std::string>();
    for (const auto& f : c["parameter_files"]) s.options.parameter_files.push_back(f.as<std::string>());
    for (const auto& kv : c["parameters"]) {
      s.options.parameter_overrides.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    }
    for (const auto& kv : c["remaps"]) s.options.remaps[kv.first.as<std::string>()] = kv.second.as<std::string>();
    out.push_back(std::move(s));
  }
  return out;
}

int run_components(const std::vector<ComponentSpec>& specs, std::size_t threads, const std::string& process_name) {
  install_signal_handlers();
  std::vector<std::shared_ptr<Node>> nodes;
  for (const auto& spec : specs) {
    const std::string label =
        "'" + (spec.options.name.empty() ? spec.plugin : spec.options.name) + "' (" + spec.plugin + ")";
    try {
      NodeOptions options = spec.options;
      if (options.name.empty()) {
        // Default node name: the class name without namespaces, in snake case.
        std::string base =
            spec.plugin.substr(spec.plugin.rfind(':') == std::string::npos ? 0 : spec.plugin.rfind(':') + 1);
        std::string snake;
        for (char ch : base) {
          if (std::isupper(static_cast<unsigned char>(ch)) && !snake.empty()) snake += '_';
          snake += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        }
        options.name = snake;
      }
      nodes.push_back(make_component(spec.plugin, options));
      std::fprintf(stderr, "[%s] loaded component %s as %s\n", process_name.c_str(), spec.plugin.c_str(),
                   nodes.back()->fully_qualified_name().c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "[%s] failed to load component %s: %s\n", process_name.c_str(), label.c_str(), e.what());
      return 1;
    }
  }
  Executor executor(threads);
  for (auto& n : nodes) executor.add_node(n);
  executor.spin();
  std::fprintf(stderr, "[%s] shutting down %zu component(s)\n", process_name.c_str(), nodes.size());
  return 0;
}

}  // namespace mpar::rt
