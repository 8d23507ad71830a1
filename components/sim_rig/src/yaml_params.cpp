// SPDX-License-Identifier: Apache-2.0
#include "yaml_params.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace mpar::sim_rig {

void ErrorList::throw_if_any(const std::string& what) const {
  if (errors_.empty()) return;
  std::string text =
      "invalid " + what + " (" + std::to_string(errors_.size()) + " problem" + (errors_.size() == 1 ? "" : "s") + "):";
  for (const auto& e : errors_) text += "\n  " + e;
  throw std::invalid_argument(text);
}

MapReader::MapReader(YAML::Node node, std::string path, ErrorList* errors)
    : node_(std::move(node)), path_(std::move(path)), errors_(errors) {}

bool MapReader::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

YAML::Node MapReader::get(const std::string& key, bool required) {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node child = node_[key];
  if (!child.IsDefined() || child.IsNull()) {
    if (required) errors_->add(path_of(key), "missing required key");
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return child;
}

namespace {

std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a map";
  return "nothing";
}

bool as_double(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}

}  // namespace

void MapReader::read(const std::string& key, double& out, bool required) {
  const YAML::Node n = get(key, required);
  if (!n.IsDefined()) return;
  double v = 0.0;
  if (!as_double(n, v)) {
    errors_->add(path_of(key), "expected a number (got " + shown(n) + ")");
  } else if (!std::isfinite(v)) {
    errors_->add(path_of(key), "must be finite (got " + shown(n) + ")");
  } else {
    out = v;
  }
}

void MapReader::read(const std::string& key, int& out, bool required) {
  const YAML::Node n = get(key, required);
  if (!n.IsDefined()) return;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not scalar");
    out = n.as<int>();
  } catch (const YAML::Exception&) {
    errors_->add(path_of(key), "expected an integer (got " + shown(n) + ")");
  }
}

void MapReader::read(const std::string& key, bool& out, bool required) {
  const YAML::Node n = get(key, required);
  if (!n.IsDefined()) return;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not scalar");
    out = n.as<bool>();
  } catch (const YAML::Exception&) {
    errors_->add(path_of(key), "expected true or false (got " + shown(n) + ")");
  }
}

void MapReader::read(const std::string& key, std::string& out, bool required) {
  const YAML::Node n = get(key, required);
  if (!n.IsDefined()) return;
  if (!n.IsScalar()) {
    errors_->add(path_of(key), "expected a string (got " + shown(n) + ")");
    return;
  }
  out = n.Scalar();
}

void MapReader::read(const std::string& key, std::vector<double>& out, bool required) {
  const YAML::Node n = get(key, required);
  if (!n.IsDefined()) return;
  if (!n.IsSequence()) {
    errors_->add(path_of(key), "expected a sequence of numbers (got " + shown(n) + ")");
    return;
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    if (!as_double(n[i], v) || !std::isfinite(v)) {
      errors_->add(path_of(key) + "[" + std::to_string(i) + "]", "expected a finite number (got " + shown(n[i]) + ")");
      return;
    }
    values.push_back(v);
  }
  out = std::move(values);
}

void MapReader::read(const std::string& key, Eigen::Vector2d& out, bool required) {
  std::vector<double> v;
  const bool present = has(key);
  read(key, v, required);
  if (!present || v.empty()) return;
  if (v.size() != 2) {
    errors_->add(path_of(key), "expected 2 numbers (got " + std::to_string(v.size()) + ")");
    return;
  }
  out = Eigen::Vector2d(v[0], v[1]);
}

void MapReader::read(const std::string& key, Eigen::Vector3d& out, bool required) {
  std::vector<double> v;
  const bool present = has(key);
  read(key, v, required);
  if (!present || v.empty()) return;
  if (v.size() != 3) {
    errors_->add(path_of(key), "expected 3 numbers (got " + std::to_string(v.size()) + ")");
    return;
  }
  out = Eigen::Vector3d(v[0], v[1], v[2]);
}

std::optional<MapReader> MapReader::map(const std::string& key, bool required) {
  const YAML::Node n = get(key, required);
  if (!n.IsDefined()) return std::nullopt;
  if (!n.IsMap()) {
    errors_->add(path_of(key), "expected a map (got " + shown(n) + ")");
    return std::nullopt;
  }
  return MapReader(n, path_of(key), errors_);
}

std::vector<MapReader> MapReader::map_list(const std::string& key, bool required) {
  std::vector<MapReader> out;
  const YAML::Node n = get(key, required);
  if (!n.IsDefined()) return out;
  if (!n.IsSequence()) {
    errors_->add(path_of(key), "expected a sequence of maps (got " + shown(n) + ")");
    return out;
  }
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item_path = path_of(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) {
      errors_->add(item_path, "expected a map (got " + shown(n[i]) + ")");
      continue;
    }
    out.emplace_back(n[i], item_path, errors_);
  }
  return out;
}

void MapReader::finish() {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (used_.count(key) == 0) errors_->add(path_of(key), "unknown key");
  }
}

std::optional<YAML::Node> load_yaml_map(const std::string& file, ErrorList& errors) {
  if (!std::filesystem::is_regular_file(file)) {
    errors.add("", "file does not exist or is not a regular file");
    return std::nullopt;
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    errors.add("", std::string("malformed YAML: ") + e.what());
    return std::nullopt;
  }
  if (!root.IsMap()) {
    errors.add("", "the document must be a map");
    return std::nullopt;
  }
  return root;
}

}  // namespace mpar::sim_rig
