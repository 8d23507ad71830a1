// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/qos.hpp"

#include <limits>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace mpar::bag {

QosProfile QosProfile::sensor_data() {
  QosProfile q;
  q.depth = 5;
  q.reliability = Reliability::kBestEffort;
  return q;
}

QosProfile QosProfile::default_profile() { return QosProfile{}; }

QosProfile QosProfile::latched() {
  QosProfile q;
  q.depth = 1;
  q.durability = Durability::kTransientLocal;
  return q;
}

namespace {

const char* history_name(QosProfile::History h) {
  switch (h) {
    case QosProfile::History::kSystemDefault: return "system_default";
    case QosProfile::History::kKeepLast: return "keep_last";
    case QosProfile::History::kKeepAll: return "keep_all";
    case QosProfile::History::kUnknown: return "unknown";
  }
  return "unknown";
}
const char* reliability_name(QosProfile::Reliability r) {
  switch (r) {
    case QosProfile::Reliability::kSystemDefault: return "system_default";
    case QosProfile::Reliability::kReliable: return "reliable";
    case QosProfile::Reliability::kBestEffort: return "best_effort";
    case QosProfile::Reliability::kUnknown: return "unknown";
  }
  return "unknown";
}
const char* durability_name(QosProfile::Durability d) {
  switch (d) {
    case QosProfile::Durability::kSystemDefault: return "system_default";
    case QosProfile::Durability::kTransientLocal: return "transient_local";
    case QosProfile::Durability::kVolatile: return "volatile";
    case QosProfile::Durability::kUnknown: return "unknown";
  }
  return "unknown";
}
const char* liveliness_name(QosProfile::Liveliness l) {
  switch (l) {
    case QosProfile::Liveliness::kSystemDefault: return "system_default";
    case QosProfile::Liveliness::kAutomatic: return "automatic";
    case QosProfile::Liveliness::kManualByTopic: return "manual_by_topic";
    case QosProfile::Liveliness::kUnknown: return "unknown";
  }
  return "unknown";
}

// rosbag2 stores RMW_DURATION_INFINITE as INT64_MAX nanoseconds split into sec/nsec.
std::string duration(const char* key, int64_t ns) {
  const uint64_t v = ns < 0 ? static_cast<uint64_t>(std::numeric_limits<int64_t>::max()) : static_cast<uint64_t>(ns);
  return std::string("  ") + key + ":\n    sec: " + std::to_string(v / 1000000000ull) +
         "\n    nsec: " + std::to_string(v % 1000000000ull) + "\n";
}

}  // namespace

std::string qos_profiles_to_yaml(const std::vector<QosProfile>& profiles, QosYamlStyle style) {
  const bool named = style == QosYamlStyle::kNamed;
  std::string y;
  for (const auto& q : profiles) {
    y += "- history: " + (named ? std::string(history_name(q.history)) : std::to_string(static_cast<int>(q.history))) +
         "\n";
    y += "  depth: " + std::to_string(q.depth) + "\n";
    y += "  reliability: " +
         (named ? std::string(reliability_name(q.reliability)) : std::to_string(static_cast<int>(q.reliability))) +
         "\n";
    y += "  durability: " +
         (named ? std::string(durability_name(q.durability)) : std::to_string(static_cast<int>(q.durability))) + "\n";
    y += duration("deadline", q.deadline_ns);
    y += duration("lifespan", q.lifespan_ns);
    y += "  liveliness: " +
         (named ? std::string(liveliness_name(q.liveliness)) : std::to_string(static_cast<int>(q.liveliness))) + "\n";
    y += duration("liveliness_lease_duration", q.liveliness_lease_duration_ns);
    y += std::string("  avoid_ros_namespace_conventions: ") + (q.avoid_ros_namespace_conventions ? "true" : "false");
    y += "\n";
  }
  if (!y.empty()) y.pop_back();  // rosbag2's YAML emitter ends without a newline
  return y;
}

}  // namespace mpar::bag

namespace mpar::bag {

namespace {

// A policy given as its rmw enum value or its lower-case name; `names` is indexed by value.
template <class E>
E parse_policy(const YAML::Node& node, const char* key, const std::vector<const char*>& names) {
  const YAML::Node v = node[key];
  if (!v) return static_cast<E>(0);
  const std::string text = v.as<std::string>();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != nullptr && text == names[i]) return static_cast<E>(i);
  }
  std::size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < 0 || value >= static_cast<int>(names.size())) {
    throw std::invalid_argument(std::string(key) + ": unknown value '" + text + "'");
  }
  return static_cast<E>(value);
}

}  // namespace

std::vector<QosProfile> qos_profiles_from_yaml(const std::string& yaml, std::string* error) {
  try {
    const YAML::Node root = YAML::Load(yaml);
    std::vector<QosProfile> out;
    if (root.IsNull()) return out;
    if (!root.IsSequence()) throw std::invalid_argument("offered_qos_profiles must be a YAML sequence");
    for (const auto& node : root) {
      if (!node.IsMap()) throw std::invalid_argument("each offered QoS profile must be a map");
      QosProfile q;
      q.history =
          parse_policy<QosProfile::History>(node, "history", {"system_default", "keep_last", "keep_all", "unknown"});
      q.reliability = parse_policy<QosProfile::Reliability>(node, "reliability",
                                                            {"system_default", "reliable", "best_effort", "unknown"});
      q.durability = parse_policy<QosProfile::Durability>(node, "durability",
                                                          {"system_default", "transient_local", "volatile", "unknown"});
      if (node["depth"]) q.depth = node["depth"].as<uint32_t>();
      out.push_back(q);
    }
    return out;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return {};
  }
}

}  // namespace mpar::bag
