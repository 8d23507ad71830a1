// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace mpar::rt {

/// A configuration error: the message names the source file (if any), the node and the key.
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using ParameterValue = std::variant<bool, std::int64_t, double, std::string, std::vector<bool>,
                                    std::vector<std::int64_t>, std::vector<double>, std::vector<std::string>>;

/// "bool", "integer", "double", "string", "bool array", ...
std::string parameter_type_name(const ParameterValue& v);
std::string parameter_value_to_string(const ParameterValue& v);

struct ParameterDescriptor {
  std::string description;
  bool read_only = false;
  /// Inclusive numeric range, applied to integers, doubles and every element of their arrays.
  std::optional<double> min;
  std::optional<double> max;
  /// Allowed values for string parameters; empty means any.
  std::vector<std::string> choices;

  /// A number (or every element of a list) in [lo, hi].
  static ParameterDescriptor in_range(double lo, double hi, std::string description = {}) {
    ParameterDescriptor d;
    d.description = std::move(description);
    d.min = lo;
    d.max = hi;
    return d;
  }
  /// A string that must be one of `values`.
  static ParameterDescriptor one_of(std::vector<std::string> values, std::string description = {}) {
    ParameterDescriptor d;
    d.description = std::move(description);
    d.choices = std::move(values);
    return d;
  }
};

/// A value given from outside the node, with where it came from for error messages.
struct ParameterOverride {
  ParameterValue value;
  std::string source;     ///< file path, or "command line"
  bool wildcard = false;  ///< came from a "/**" section: unknown keys there are not errors
};

/// Reads ROS 2 parameter files (`node: {ros__parameters: {...}}`, `/**` wildcards, nested
/// namespaces and nested parameter maps flattened with '.') and keeps the entries that apply to
/// the node `fully_qualified_name`. Throws ParameterError for unreadable or malformed files.
std::map<std::string, ParameterOverride> load_parameter_file(const std::string& path,
                                                             const std::string& fully_qualified_name);

/// Parses the value of a `-p name:=value` argument as YAML (so "3" is an integer, "[1.0, 2.0]" an
/// array). Throws ParameterError.
ParameterValue parse_parameter_value(const std::string& text, const std::string& context);

}  // namespace mpar::rt
