// SPDX-License-Identifier: Apache-2.0
#pragma once

// Strict reading of small YAML parameter files: every missing, mistyped or unknown key is
// collected with the file and its key path, then reported in one std::invalid_argument.

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mpar::bim::yaml {

class Problems {
 public:
  explicit Problems(std::string file) : file_(std::move(file)) {}
  void add(const std::string& key, const std::string& rule);
  /// Adds messages already shaped "key: rule".
  void add_keyed(const std::vector<std::string>& key_rules);
  bool empty() const { return list_.empty(); }
  std::size_t count() const { return list_.size(); }
  /// Throws std::invalid_argument("invalid <what> <file> (n problems): ...") if there is any.
  void throw_if_any(const std::string& what) const;

 private:
  std::string file_;
  std::vector<std::string> list_;
};

/// One YAML map. Reads mark keys as known; reject_unknown() reports the others.
class Map {
 public:
  Map(YAML::Node node, std::string path, Problems* problems);

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  Problems& problems() const { return *problems_; }

  void number(const std::string& key, double& out, bool required);
  void integer(const std::string& key, int& out, bool required);
  void unsigned32(const std::string& key, std::uint32_t& out, bool required);
  void flag(const std::string& key, bool& out, bool required);
  void text(const std::string& key, std::string& out, bool required);
  void vec2(const std::string& key, Eigen::Vector2d& out, bool required);
  void vec3(const std::string& key, Eigen::Vector3d& out, bool required);
  /// A sequence of [x, y, z] triples.
  void vec3_list(const std::string& key, std::vector<Eigen::Vector3d>& out, bool required);

  std::optional<Map> map(const std::string& key, bool required);
  std::vector<Map> map_list(const std::string& key, bool required);

  void reject_unknown();

 private:
  /// The child (Undefined when absent or null; a problem is recorded when required).
  YAML::Node child(const std::string& key, bool required);
  YAML::Node node_;
  std::string path_;
  Problems* problems_;
  std::set<std::string> known_;
};

/// Parses `node` as [x, y, z] of finite numbers; records a problem under `key` otherwise.
bool parse_vec3(const YAML::Node& node, const std::string& key, Problems& problems, Eigen::Vector3d& out);

/// Loads a document whose root is a map; problems: missing file, syntax error, non-map root.
std::optional<YAML::Node> load_root_map(const std::string& file, Problems& problems);

}  // namespace mpar::bim::yaml
