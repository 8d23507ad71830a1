// SPDX-License-Identifier: Apache-2.0
#pragma once
// Launch-file `param` values as the YAML text a node parses (`-p name:=text`, or the container
// spec), typed as ROS 2 launch types them: launch_ros reads every string value (quoted in the
// launch file, or made by a substitution) as YAML, so `value: "2.0"` is a double, `"[a, b]"` a
// string list and `"'2.0'"` the string 2.0. Whether the type then fits the declared parameter is
// the node's check; these functions only refuse what no parameter can hold.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "launch/launch_file.hpp"
#include "mpar/runtime/parameters.hpp"

namespace mpar::launch {

inline YAML::Node load_value_yaml(const std::string& text, const std::string& where) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw LaunchError(where + ": value '" + text + "' is not valid YAML (string values are read as YAML, as ROS 2 " +
                      "launch does; write \"'...'\" to keep a text as it is): " + e.msg);
  }
}

/// One scalar of the launch file (after substitutions): its text is the value's YAML. Throws
/// LaunchError when that YAML is malformed or a map, or a list with a non-scalar element.
inline std::string scalar_value_text(const std::string& text, const std::string& where) {
  const YAML::Node n = load_value_yaml(text, where);
  const std::string rule = "a parameter value is a scalar or a list of scalars";
  if (n.IsMap()) throw LaunchError(where + ": value '" + text + "' reads as a YAML map; " + rule);
  if (n.IsSequence()) {
    for (const auto& e : n) {
      if (!e.IsScalar())
        throw LaunchError(where + ": value '" + text + "' is a list with a nested list or map; " + rule);
    }
  }
  return text;
}

/// A list of the launch file: each element's text (after substitutions) is read as YAML by
/// itself, as launch_ros does. Elements that are all bools, all numbers (integers and doubles
/// make doubles) or all strings keep their types; a mix becomes a list of the elements' texts
/// as strings (launch_ros does the same). Throws LaunchError for an element that is not a scalar.
inline std::string list_value_text(const std::vector<std::string>& items, const std::string& where) {
  std::vector<rt::ParameterValue> values;
  std::vector<std::string> scalars;  // each element's YAML scalar, without comments or spaces
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    const YAML::Node n = load_value_yaml(items[i], w);
    if (!n.IsScalar() && !n.IsNull()) {
      throw LaunchError(w + ": list element '" + items[i] + "' reads as a YAML " + (n.IsMap() ? "map" : "list") +
                        "; list elements must be scalars");
    }
    try {
      values.push_back(rt::parse_parameter_value(items[i], w));
    } catch (const rt::ParameterError& e) {
      throw LaunchError(e.what());
    }
    scalars.push_back(n.IsScalar() ? n.Scalar() : items[i]);
  }
  auto all = [&](auto pred) {
    for (const auto& v : values) {
      if (!pred(v)) return false;
    }
    return true;
  };
  const bool bools = all([](const rt::ParameterValue& v) { return std::holds_alternative<bool>(v); });
  const bool numbers = all([](const rt::ParameterValue& v) {
    return std::holds_alternative<std::int64_t>(v) || std::holds_alternative<double>(v);
  });
  const bool strings = all([](const rt::ParameterValue& v) { return std::holds_alternative<std::string>(v); });
  auto quoted = [](const std::string& s) {
    std::string out = "'";
    for (char ch : s) out += ch == '\'' ? std::string("''") : std::string(1, ch);
    return out + "'";
  };
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += i ? ", " : "";
    if (bools || numbers) {
      out += scalars[i];
    } else if (strings) {
      out += quoted(std::get<std::string>(values[i]));
    } else {
      out += quoted(items[i]);
    }
  }
  return out + "]";
}

}  // namespace mpar::launch
