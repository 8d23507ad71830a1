// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

/// Helpers shared by the MPAR YAML loaders (tag maps, calibration, content): every violation of a
/// document is collected and reported as "<file>: <key>: <rule>; ...".
namespace mpar::planar_pose::detail {

/// Whole file; throws std::invalid_argument naming the file if it cannot be read.
std::string read_text_file(const std::string& path);
/// Parses a YAML file; throws std::invalid_argument naming the file for missing or malformed files.
YAML::Node load_yaml_file(const std::string& path);
YAML::Node load_yaml_text(const std::string& text, const std::string& source);

/// Collects every violation of a document, then throws them together (file, key, rule).
class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  void error(const std::string& key, const std::string& rule);
  bool ok() const { return errors_.empty(); }
  /// Throws std::invalid_argument with all collected errors, if any.
  void finish() const;

  /// False (with an error) unless `node` is a map; flags keys outside `allowed`.
  bool check_map(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> allowed);
  bool has(const YAML::Node& map, const char* key) const { return map[key].IsDefined() && !map[key].IsNull(); }

  std::optional<double> number(const YAML::Node& map, const std::string& path, const char* key, bool required = true);
  std::optional<int> integer(const YAML::Node& map, const std::string& path, const char* key, bool required = true);
  std::optional<std::string> text(const YAML::Node& map, const std::string& path, const char* key,
                                  bool required = true);
  std::optional<bool> boolean(const YAML::Node& map, const std::string& path, const char* key, bool required = true);
  /// A flow sequence of finite numbers; `expected` = 0 accepts any length.
  std::optional<std::vector<double>> numbers(const YAML::Node& map, const std::string& path, const char* key,
                                             std::size_t expected, bool required = true);
  /// A sequence of `count` points [x, y, z] of finite numbers.
  std::optional<std::vector<std::array<double, 3>>> points3(const YAML::Node& map, const std::string& path,
                                                            const char* key, std::size_t count, bool required = true);

 private:
  static std::string join(const std::string& path, const char* key);
  std::string source_;
  std::vector<std::string> errors_;
};

}  // namespace mpar::planar_pose::detail
