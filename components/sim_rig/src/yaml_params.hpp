// SPDX-License-Identifier: Apache-2.0
#pragma once

// Strict YAML reading: every problem (missing key, wrong type, unknown key) is collected with the
// file and the full key path, so one exception can report all of them at once.

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mpar::sim_rig {

class ErrorList {
 public:
  explicit ErrorList(std::string file) : file_(std::move(file)) {}
  void add(const std::string& key_path, const std::string& rule) {
    errors_.push_back(file_ + ": " + (key_path.empty() ? std::string("<root>") : key_path) + ": " + rule);
  }
  /// Adds messages that already start with "key: rule".
  void add_all(const std::vector<std::string>& key_rules) {
    for (const auto& kr : key_rules) errors_.push_back(file_ + ": " + kr);
  }
  bool empty() const { return errors_.empty(); }
  /// Throws std::invalid_argument listing every error, if there are any.
  void throw_if_any(const std::string& what) const;
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::string> errors_;
};

/// One YAML map being read. Call finish() after reading to report keys that were never asked for.
class MapReader {
 public:
  MapReader(YAML::Node node, std::string path, ErrorList* errors);

  bool has(const std::string& key) const;
  std::string path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& path() const { return path_; }
  ErrorList& errors() const { return *errors_; }

  /// Reads a scalar/vector into `out`; missing keys are errors when `required`, else `out` stays.
  void read(const std::string& key, double& out, bool required);
  void read(const std::string& key, int& out, bool required);
  void read(const std::string& key, bool& out, bool required);
  void read(const std::string& key, std::string& out, bool required);
  void read(const std::string& key, Eigen::Vector2d& out, bool required);
  void read(const std::string& key, Eigen::Vector3d& out, bool required);
  void read(const std::string& key, std::vector<double>& out, bool required);

  /// A nested map (nullopt if absent or not a map; an error is recorded when required or malformed).
  std::optional<MapReader> map(const std::string& key, bool required);
  /// A sequence of maps (empty if absent; an error is recorded when required or malformed).
  std::vector<MapReader> map_list(const std::string& key, bool required);

  /// Records "unknown key" for every key of this map that was never read.
  void finish();

 private:
  YAML::Node get(const std::string& key, bool required);
  YAML::Node node_;
  std::string path_;
  ErrorList* errors_;
  std::set<std::string> used_;
};

/// Loads a YAML document whose root must be a map; errors go to `errors` (missing file, syntax).
std::optional<YAML::Node> load_yaml_map(const std::string& file, ErrorList& errors);

}  // namespace mpar::sim_rig
