// SPDX-License-Identifier: Apache-2.0
#include "strict_yaml.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace mpar::bim::yaml {
namespace {

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a map";
  return "nothing";
}

std::optional<double> to_number(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

}  // namespace

void Problems::add(const std::string& key, const std::string& rule) {
  list_.push_back(file_ + ": " + (key.empty() ? std::string("<document>") : key) + ": " + rule);
}

void Problems::add_keyed(const std::vector<std::string>& key_rules) {
  for (const std::string& kr : key_rules) list_.push_back(file_ + ": " + kr);
}

void Problems::throw_if_any(const std::string& what) const {
  if (list_.empty()) return;
  std::string msg = "invalid " + what + " " + file_ + " (" + std::to_string(list_.size()) +
                    (list_.size() == 1 ? " problem):" : " problems):");
  for (const std::string& p : list_) msg += "\n  " + p;
  throw std::invalid_argument(msg);
}

Map::Map(YAML::Node node, std::string path, Problems* problems)
    : node_(std::move(node)), path_(std::move(path)), problems_(problems) {}

YAML::Node Map::child(const std::string& key, bool required) {
  known_.insert(key);
  const YAML::Node c = node_.IsMap() ? node_[key] : YAML::Node(YAML::NodeType::Undefined);
  if (!c.IsDefined() || c.IsNull()) {
    if (required) problems_->add(key_path(key), "missing required key");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return c;
}

void Map::number(const std::string& key, double& out, bool required) {
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return;
  const auto v = to_number(c);
  if (!v) {
    problems_->add(key_path(key), "expected a number (got " + describe(c) + ")");
  } else if (!std::isfinite(*v)) {
    problems_->add(key_path(key), "must be finite (got " + describe(c) + ")");
  } else {
    out = *v;
  }
}

void Map::integer(const std::string& key, int& out, bool required) {
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return;
  try {
    if (!c.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    out = c.as<int>();
  } catch (const YAML::Exception&) {
    problems_->add(key_path(key), "expected an integer (got " + describe(c) + ")");
  }
}

void Map::unsigned32(const std::string& key, std::uint32_t& out, bool required) {
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return;
  try {
    if (!c.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    const auto v = c.as<long long>();
    if (v < 0 || v > static_cast<long long>(std::numeric_limits<std::uint32_t>::max())) {
      throw YAML::Exception(YAML::Mark::null_mark(), "");
    }
    out = static_cast<std::uint32_t>(v);
  } catch (const YAML::Exception&) {
    problems_->add(key_path(key), "expected an integer in [0, 4294967295] (got " + describe(c) + ")");
  }
}

void Map::flag(const std::string& key, bool& out, bool required) {
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return;
  try {
    if (!c.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    out = c.as<bool>();
  } catch (const YAML::Exception&) {
    problems_->add(key_path(key), "expected true or false (got " + describe(c) + ")");
  }
}

void Map::text(const std::string& key, std::string& out, bool required) {
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return;
  if (!c.IsScalar()) {
    problems_->add(key_path(key), "expected a string (got " + describe(c) + ")");
    return;
  }
  out = c.Scalar();
}

bool parse_vec3(const YAML::Node& node, const std::string& key, Problems& problems, Eigen::Vector3d& out) {
  if (!node.IsSequence() || node.size() != 3) {
    problems.add(key, "expected [x, y, z] (got " +
                          (node.IsSequence() ? std::to_string(node.size()) + " values" : describe(node)) + ")");
    return false;
  }
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto x = to_number(node[i]);
    if (!x || !std::isfinite(*x)) {
      problems.add(key + "[" + std::to_string(i) + "]", "expected a finite number (got " + describe(node[i]) + ")");
      return false;
    }
    v(static_cast<Eigen::Index>(i)) = *x;
  }
  out = v;
  return true;
}

void Map::vec2(const std::string& key, Eigen::Vector2d& out, bool required) {
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return;
  if (!c.IsSequence() || c.size() != 2) {
    problems_->add(key_path(key), "expected [a, b] (got " + describe(c) + ")");
    return;
  }
  Eigen::Vector2d v;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto x = to_number(c[i]);
    if (!x || !std::isfinite(*x)) {
      problems_->add(key_path(key) + "[" + std::to_string(i) + "]",
                     "expected a finite number (got " + describe(c[i]) + ")");
      return;
    }
    v(static_cast<Eigen::Index>(i)) = *x;
  }
  out = v;
}

void Map::vec3(const std::string& key, Eigen::Vector3d& out, bool required) {
  const YAML::Node c = child(key, required);
  if (c.IsDefined()) parse_vec3(c, key_path(key), *problems_, out);
}

void Map::vec3_list(const std::string& key, std::vector<Eigen::Vector3d>& out, bool required) {
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return;
  if (!c.IsSequence()) {
    problems_->add(key_path(key), "expected a sequence of [x, y, z] (got " + describe(c) + ")");
    return;
  }
  std::vector<Eigen::Vector3d> list;
  bool ok = true;
  for (std::size_t i = 0; i < c.size(); ++i) {
    Eigen::Vector3d v;
    if (parse_vec3(c[i], key_path(key) + "[" + std::to_string(i) + "]", *problems_, v)) {
      list.push_back(v);
    } else {
      ok = false;
    }
  }
  if (ok) out = std::move(list);
}

std::optional<Map> Map::map(const std::string& key, bool required) {
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return std::nullopt;
  if (!c.IsMap()) {
    problems_->add(key_path(key), "expected a map (got " + describe(c) + ")");
    return std::nullopt;
  }
  return Map(c, key_path(key), problems_);
}

std::vector<Map> Map::map_list(const std::string& key, bool required) {
  std::vector<Map> out;
  const YAML::Node c = child(key, required);
  if (!c.IsDefined()) return out;
  if (!c.IsSequence()) {
    problems_->add(key_path(key), "expected a sequence of maps (got " + describe(c) + ")");
    return out;
  }
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::string item = key_path(key) + "[" + std::to_string(i) + "]";
    if (c[i].IsMap()) {
      out.emplace_back(c[i], item, problems_);
    } else {
      problems_->add(item, "expected a map (got " + describe(c[i]) + ")");
    }
  }
  return out;
}

void Map::reject_unknown() {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (known_.count(key) == 0) problems_->add(key_path(key), "unknown key");
  }
}

std::optional<YAML::Node> load_root_map(const std::string& file, Problems& problems) {
  if (!std::filesystem::is_regular_file(file)) {
    problems.add("", "file does not exist or is not a regular file");
    return std::nullopt;
  }
  try {
    YAML::Node root = YAML::LoadFile(file);
    if (!root.IsMap()) {
      problems.add("", "the document must be a map");
      return std::nullopt;
    }
    return root;
  } catch (const YAML::Exception& e) {
    problems.add("", std::string("malformed YAML: ") + e.what());
    return std::nullopt;
  }
}

}  // namespace mpar::bim::yaml
