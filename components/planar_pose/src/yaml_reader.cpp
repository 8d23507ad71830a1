// SPDX-License-Identifier: Apache-2.0
#include "mpar/planar_pose/yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mpar::planar_pose::detail {

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

YAML::Node load_yaml_file(const std::string& path) { return load_yaml_text(read_text_file(path), path); }

YAML::Node load_yaml_text(const std::string& text, const std::string& source) {
  try {
    YAML::Node node = YAML::Load(text);
    if (!node.IsDefined() || node.IsNull()) throw std::invalid_argument(source + ": empty document");
    return node;
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": malformed YAML: " + e.what());
  }
}

void YamlReader::error(const std::string& key, const std::string& rule) { errors_.push_back(key + ": " + rule); }

void YamlReader::finish() const {
  if (errors_.empty()) return;
  std::ostringstream out;
  out << source_ << ": ";
  for (std::size_t i = 0; i < errors_.size(); ++i) out << (i ? "; " : "") << errors_[i];
  throw std::invalid_argument(out.str());
}

std::string YamlReader::join(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

bool YamlReader::check_map(const YAML::Node& node, const std::string& path,
                           std::initializer_list<const char*> allowed) {
  if (!node.IsMap()) {
    error(path.empty() ? "<root>" : path, "must be a map");
    return false;
  }
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>("");
    bool known = false;
    for (const char* name : allowed) known = known || key == name;
    if (!known) error(path.empty() ? key : path + "." + key, "unknown key");
  }
  return true;
}

std::optional<double> YamlReader::number(const YAML::Node& map, const std::string& path, const char* key,
                                         bool required) {
  const std::string name = join(path, key);
  if (!has(map, key)) {
    if (required) error(name, "required");
    return std::nullopt;
  }
  try {
    const double v = map[key].as<double>();
    if (!std::isfinite(v)) {
      error(name, "must be a finite number");
      return std::nullopt;
    }
    return v;
  } catch (const YAML::Exception&) {
    error(name, "must be a number");
    return std::nullopt;
  }
}

std::optional<int> YamlReader::integer(const YAML::Node& map, const std::string& path, const char* key, bool required) {
  const std::string name = join(path, key);
  if (!has(map, key)) {
    if (required) error(name, "required");
    return std::nullopt;
  }
  try {
    return map[key].as<int>();
  } catch (const YAML::Exception&) {
    error(name, "must be an integer");
    return std::nullopt;
  }
}

std::optional<std::string> YamlReader::text(const YAML::Node& map, const std::string& path, const char* key,
                                            bool required) {
  const std::string name = join(path, key);
  if (!has(map, key)) {
    if (required) error(name, "required");
    return std::nullopt;
  }
  if (!map[key].IsScalar()) {
    error(name, "must be a string");
    return std::nullopt;
  }
  return map[key].as<std::string>();
}

std::optional<bool> YamlReader::boolean(const YAML::Node& map, const std::string& path, const char* key,
                                        bool required) {
  const std::string name = join(path, key);
  if (!has(map, key)) {
    if (required) error(name, "required");
    return std::nullopt;
  }
  try {
    return map[key].as<bool>();
  } catch (const YAML::Exception&) {
    error(name, "must be true or false");
    return std::nullopt;
  }
}

std::optional<std::vector<double>> YamlReader::numbers(const YAML::Node& map, const std::string& path, const char* key,
                                                       std::size_t expected, bool required) {
  const std::string name = join(path, key);
  if (!has(map, key)) {
    if (required) error(name, "required");
    return std::nullopt;
  }
  const YAML::Node seq = map[key];
  if (!seq.IsSequence()) {
    error(name, "must be a sequence of numbers");
    return std::nullopt;
  }
  if (expected != 0 && seq.size() != expected) {
    error(name, "must have " + std::to_string(expected) + " elements, has " + std::to_string(seq.size()));
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    try {
      const double v = seq[i].as<double>();
      if (!std::isfinite(v)) {
        error(name + "[" + std::to_string(i) + "]", "must be a finite number");
        return std::nullopt;
      }
      out.push_back(v);
    } catch (const YAML::Exception&) {
      error(name + "[" + std::to_string(i) + "]", "must be a number");
      return std::nullopt;
    }
  }
  return out;
}

std::optional<std::vector<std::array<double, 3>>> YamlReader::points3(const YAML::Node& map, const std::string& path,
                                                                      const char* key, std::size_t count,
                                                                      bool required) {
  const std::string name = join(path, key);
  if (!has(map, key)) {
    if (required) error(name, "required");
    return std::nullopt;
  }
  const YAML::Node seq = map[key];
  if (!seq.IsSequence() || seq.size() != count) {
    error(name, "must be a sequence of " + std::to_string(count) + " points [x, y, z]");
    return std::nullopt;
  }
  std::vector<std::array<double, 3>> out;
  for (std::size_t i = 0; i < count; ++i) {
    const YAML::Node p = seq[i];
    const std::string item = name + "[" + std::to_string(i) + "]";
    if (!p.IsSequence() || p.size() != 3) {
      error(item, "must be [x, y, z]");
      return std::nullopt;
    }
    std::array<double, 3> xyz{};
    for (std::size_t k = 0; k < 3; ++k) {
      try {
        xyz[k] = p[k].as<double>();
      } catch (const YAML::Exception&) {
        error(item, "must be numbers");
        return std::nullopt;
      }
      if (!std::isfinite(xyz[k])) {
        error(item, "must be finite");
        return std::nullopt;
      }
    }
    out.push_back(xyz);
  }
  return out;
}

}  // namespace mpar::planar_pose::detail
