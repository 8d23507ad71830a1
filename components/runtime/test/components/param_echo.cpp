// SPDX-License-Identifier: Apache-2.0
// Test component: declares one parameter of each type and logs the values it got, with their
// types, in one line ("param_echo: name=value (type) ..."), for the launch tests.
#include <string>
#include <utility>
#include <vector>

#include <mpar/runtime/component.hpp>

namespace mpar::rt_test {

class ParamEcho : public rt::Node {
 public:
  explicit ParamEcho(const rt::NodeOptions& options) : rt::Node(options) {
    const std::vector<std::pair<std::string, rt::ParameterValue>> got = {
        {"ratio", declare_parameter<double>("ratio", 1.0)},
        {"count", declare_parameter<std::int64_t>("count", 0)},
        {"enabled", declare_parameter<bool>("enabled", false)},
        {"label", declare_parameter<std::string>("label", "")},
        {"names", declare_parameter<std::vector<std::string>>("names", {})},
        {"weights", declare_parameter<std::vector<double>>("weights", {})},
        {"ids", declare_parameter<std::vector<std::int64_t>>("ids", {})},
        {"flags", declare_parameter<std::vector<bool>>("flags", {})}};
    std::string line;
    for (const auto& [name, v] : got) {
      line += " " + name + "=" + rt::parameter_value_to_string(v) + " (" + rt::parameter_type_name(v) + ")";
    }
    logger().info("param_echo:%s", line.c_str());
  }
};

}  // namespace mpar::rt_test

MPAR_REGISTER_COMPONENT(mpar::rt_test::ParamEcho)
