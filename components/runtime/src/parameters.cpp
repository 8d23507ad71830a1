// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace mpar::rt {

namespace {

bool parse_bool(const std::string& s, bool& out) {
  if (s == "true" || s == "True" || s == "TRUE") {
    out = true;
    return true;
  }
  if (s == "false" || s == "False" || s == "FALSE") {
    out = false;
    return true;
  }
  return false;
}

bool parse_int(const std::string& s, std::int64_t& out) {
  if (s.empty()) return false;
  std::size_t pos = 0;
  try {
    out = std::stoll(s, &pos, 10);
  } catch (...) {
    return false;
  }
  return pos == s.size();
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  if (s == ".inf" || s == ".Inf") {
    out = HUGE_VAL;
    return true;
  }
  if (s == "-.inf" || s == "-.Inf") {
    out = -HUGE_VAL;
    return true;
  }
  if (s == ".nan" || s == ".NaN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  std::size_t pos = 0;
  try {
    out = std::stod(s, &pos);
  } catch (...) {
    return false;
  }
  return pos == s.size();
}

// One YAML scalar: quoted text is always a string, like in ROS 2.
ParameterValue scalar_value(const YAML::Node& n) {
  const std::string s = n.Scalar();
  if (n.Tag() != "!") {
    bool b;
    std::int64_t i;
    double d;
    if (parse_bool(s, b)) return b;
    if (parse_int(s, i)) return i;
    if (parse_double(s, d)) return d;
  }
  return s;
}

ParameterValue to_value(const YAML::Node& n, const std::string& where) {
  if (n.IsScalar()) return scalar_value(n);
  if (n.IsNull()) throw ParameterError(where + ": value is empty (null)");
  if (!n.IsSequence()) throw ParameterError(where + ": value must be a scalar or a list of scalars");
  std::vector<ParameterValue> items;
  for (const auto& e : n) {
    if (!e.IsScalar()) throw ParameterError(where + ": list elements must be scalars");
    items.push_back(scalar_value(e));
  }
  if (items.empty()) return std::vector<std::string>{};
  auto all = [&](auto pred) { return std::all_of(items.begin(), items.end(), pred); };
  if (all([](const ParameterValue& v) { return std::holds_alternative<bool>(v); })) {
    std::vector<bool> out;
    for (auto& v : items) out.push_back(std::get<bool>(v));
    return out;
  }
  if (all([](const ParameterValue& v) { return std::holds_alternative<std::int64_t>(v); })) {
    std::vector<std::int64_t> out;
    for (auto& v : items) out.push_back(std::get<std::int64_t>(v));
    return out;
  }
  if (all([](const ParameterValue& v) {
        return std::holds_alternative<std::int64_t>(v) || std::holds_alternative<double>(v);
      })) {
    std::vector<double> out;
    for (auto& v : items) {
      out.push_back(std::holds_alternative<double>(v) ? std::get<double>(v)
                                                      : static_cast<double>(std::get<std::int64_t>(v)));
    }
    return out;
  }
  if (all([](const ParameterValue& v) { return std::holds_alternative<std::string>(v); })) {
    std::vector<std::string> out;
    for (auto& v : items) out.push_back(std::get<std::string>(v));
    return out;
  }
  throw ParameterError(where + ": list mixes types (all elements must be bool, numbers, or strings)");
}

void flatten(const YAML::Node& n, const std::string& prefix, const std::string& where,
             std::map<std::string, ParameterValue>& out) {
  if (!n.IsMap()) throw ParameterError(where + ": 'ros__parameters' must be a map of parameter names to values");
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (kv.second.IsMap()) {
      flatten(kv.second, name, where, out);
    } else {
      out[name] = to_value(kv.second, where + ": parameter '" + name + "'");
    }
  }
}

std::string strip_slashes(std::string s) {
  while (!s.empty() && s.front() == '/') s.erase(s.begin());
  while (!s.empty() && s.back() == '/') s.pop_back();
  return s;
}

enum class Match { kNone, kWildcard, kSpecific };

// `pattern` is the path of keys above ros__parameters; `fqn` has no leading slash.
Match match(const std::string& pattern, const std::string& fqn) {
  const std::string p = strip_slashes(pattern);
  if (p == "**" || p == "*") return Match::kWildcard;
  if (p == fqn) return Match::kSpecific;
  const std::string base = fqn.substr(fqn.rfind('/') == std::string::npos ? 0 : fqn.rfind('/') + 1);
  if (p.find('/') == std::string::npos && p == base) return Match::kSpecific;  // name in any namespace
  if (p.rfind("**/", 0) == 0 && p.substr(3) == base) return Match::kSpecific;
  return Match::kNone;
}

void walk(const YAML::Node& n, const std::string& path, const std::string& file, const std::string& fqn,
          std::map<std::string, ParameterOverride>& out) {
  if (!n.IsMap()) {
    throw ParameterError(file + ": node '/" + fqn + "': '" + path +
                         "' must be a map (expected 'node_name: {ros__parameters: {...}}')");
  }
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    if (key == "ros__parameters") {
      const Match m = match(path, fqn);
      if (m == Match::kNone) continue;
      std::map<std::string, ParameterValue> values;
      flatten(kv.second, "", file + ": node '/" + fqn + "'", values);
      for (auto& [name, value] : values) out[name] = ParameterOverride{value, file, m == Match::kWildcard};
    } else {
      walk(kv.second, path.empty() ? key : path + "/" + key, file, fqn, out);
    }
  }
}

}  // namespace

std::map<std::string, ParameterOverride> load_parameter_file(const std::string& path,
                                                             const std::string& fully_qualified_name) {
  const std::string fqn = strip_slashes(fully_qualified_name);
  std::ifstream in(path);
  if (!in) throw ParameterError(path + ": cannot open parameter file (for node '/" + fqn + "')");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ParameterError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                         ": malformed YAML (node '/" + fqn + "', no key could be read): " + e.msg);
  }
  std::map<std::string, ParameterOverride> out;
  if (root.IsNull()) return out;
  walk(root, "", path, fqn, out);
  return out;
}

ParameterValue parse_parameter_value(const std::string& text, const std::string& context) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParameterError(context + ": value '" + text + "' is not valid YAML: " + e.msg);
  }
  // A value that YAML reads as null ("null", "~", "") is a string here: parameters have no null.
  if (n.IsNull()) return text;
  return to_value(n, context);
}

std::string parameter_type_name(const ParameterValue& v) {
  static const char* names[] = {"bool",       "integer",       "double",       "string",
                                "bool array", "integer array", "double array", "string array"};
  return names[v.index()];
}

std::string parameter_value_to_string(const ParameterValue& v) {
  std::ostringstream s;
  auto list = [&](const auto& vec) {
    s << "[";
    for (std::size_t i = 0; i < vec.size(); ++i) s << (i ? ", " : "") << vec[i];
    s << "]";
  };
  std::visit(
      [&](const auto& x) {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, bool>) {
          s << (x ? "true" : "false");
        } else if constexpr (std::is_same_v<X, std::string>) {
          s << '"' << x << '"';
        } else if constexpr (std::is_same_v<X, std::vector<bool>>) {
          std::vector<std::string> t;
          for (bool b : x) t.push_back(b ? "true" : "false");
          list(t);
        } else if constexpr (std::is_arithmetic_v<X>) {
          s << x;
        } else {
          list(x);
        }
      },
      v);
  return s.str();
}

}  // namespace mpar::rt
