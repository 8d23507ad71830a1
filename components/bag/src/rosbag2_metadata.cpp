// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/rosbag2_metadata.hpp"

#include <cstdint>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "mpar/bag/writer.hpp"

namespace mpar::bag {
namespace {

// rmw's policy names, indexed by the enum value (rmw_qos_*_policy_e); nullptr where rmw has none.
const std::vector<const char*> kHistory = {"system_default", "keep_last", "keep_all", "unknown"};
const std::vector<const char*> kReliability = {"system_default", "reliable", "best_effort", "unknown"};
const std::vector<const char*> kDurability = {"system_default", "transient_local", "volatile", "unknown"};
const std::vector<const char*> kLiveliness = {"system_default", "automatic", nullptr, "manual_by_topic", "unknown"};

// A policy as Jazzy writes it: the name; a numeric (Humble/Iron) value is translated.
YAML::Node named_policy(const YAML::Node& value, const std::vector<const char*>& names) {
  if (!value) return YAML::Node(std::string("system_default"));
  const std::string text = value.as<std::string>();
  try {
    size_t used = 0;
    const int v = std::stoi(text, &used);
    if (used == text.size() && v >= 0 && v < static_cast<int>(names.size()) && names[v] != nullptr) {
      return YAML::Node(std::string(names[v]));
    }
  } catch (const std::exception&) {
  }
  return YAML::Node(text);
}

// {sec, nsec}; absent means RMW_DURATION_INFINITE, which rosbag2 stores as INT64_MAX ns split.
YAML::Node duration(const YAML::Node& value) {
  YAML::Node n;
  if (value && value.IsMap() && value["sec"] && value["nsec"]) {
    n["sec"] = value["sec"].as<uint64_t>();
    n["nsec"] = value["nsec"].as<uint64_t>();
  } else {
    const uint64_t inf = static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
    n["sec"] = inf / 1000000000ull;
    n["nsec"] = inf % 1000000000ull;
  }
  return n;
}

// The channel's offered_qos_profiles text as the version-9 sequence of maps; a text that does not
// parse as a sequence of profiles gives an empty sequence (rosbag2 then offers its defaults).
YAML::Node qos_profiles(const std::map<std::string, std::string>& metadata) {
  YAML::Node seq(YAML::NodeType::Sequence);
  auto it = metadata.find(kOfferedQosProfilesKey);
  if (it == metadata.end()) return seq;
  YAML::Node in;
  try {
    in = YAML::Load(it->second);
  } catch (const YAML::Exception&) {
    return seq;
  }
  if (!in.IsSequence()) return seq;
  for (const auto& p : in) {
    if (!p.IsMap()) continue;
    YAML::Node q;
    try {
      q["history"] = named_policy(p["history"], kHistory);
      q["depth"] = p["depth"] ? p["depth"].as<uint64_t>() : 0;
      q["reliability"] = named_policy(p["reliability"], kReliability);
      q["durability"] = named_policy(p["durability"], kDurability);
      q["deadline"] = duration(p["deadline"]);
      q["lifespan"] = duration(p["lifespan"]);
      q["liveliness"] = named_policy(p["liveliness"], kLiveliness);
      q["liveliness_lease_duration"] = duration(p["liveliness_lease_duration"]);
      q["avoid_ros_namespace_conventions"] =
          p["avoid_ros_namespace_conventions"] ? p["avoid_ros_namespace_conventions"].as<bool>() : false;
    } catch (const YAML::Exception&) {
      continue;  // a malformed profile is left out rather than guessed
    }
    seq.push_back(q);
  }
  return seq;
}

YAML::Node nanoseconds(const char* key, uint64_t ns) {
  YAML::Node n;
  n[key] = ns;
  return n;
}

std::string file_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

std::string rosbag2_serialized_metadata(const std::vector<Schema>& schemas, const std::vector<Channel>& channels,
                                        const Statistics& statistics, const Rosbag2BagInfo& info) {
  // rosbag2 starts with starting_time = nanoseconds::max() and keeps it when no message came.
  const bool any = statistics.message_count > 0;
  const uint64_t start =
      any ? statistics.message_start_time : static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
  const uint64_t length = any ? statistics.message_end_time - statistics.message_start_time : 0;

  YAML::Node topics(YAML::NodeType::Sequence);
  for (const auto& c : channels) {
    std::string type;
    for (const auto& s : schemas) {
      if (s.id == c.schema_id) type = s.name;
    }
    YAML::Node meta;
    meta["name"] = c.topic;
    meta["type"] = type;
    meta["serialization_format"] = c.message_encoding;
    meta["offered_qos_profiles"] = qos_profiles(c.metadata);
    auto hash = c.metadata.find(kTopicTypeHashKey);
    meta["type_description_hash"] = hash == c.metadata.end() ? std::string() : hash->second;
    YAML::Node topic;
    topic["topic_metadata"] = meta;
    auto n = statistics.channel_message_counts.find(c.id);
    topic["message_count"] = n == statistics.channel_message_counts.end() ? uint64_t{0} : n->second;
    topics.push_back(topic);
  }

  YAML::Node file;
  file["path"] = info.relative_file_path;
  file["starting_time"] = nanoseconds("nanoseconds_since_epoch", start);
  file["duration"] = nanoseconds("nanoseconds", length);
  file["message_count"] = statistics.message_count;

  YAML::Node root;
  root["version"] = kRosbag2MetadataVersion;
  root["storage_identifier"] = "mcap";
  root["duration"] = nanoseconds("nanoseconds", length);
  root["starting_time"] = nanoseconds("nanoseconds_since_epoch", start);
  root["message_count"] = statistics.message_count;
  root["topics_with_message_count"] = topics;
  root["compression_format"] = "";
  root["compression_mode"] = "";
  root["relative_file_paths"] = std::vector<std::string>{info.relative_file_path};
  YAML::Node files(YAML::NodeType::Sequence);
  files.push_back(file);
  root["files"] = files;
  YAML::Node custom;  // rosbag2 encodes an empty map as a null node ("custom_data: ~")
  for (const auto& [k, v] : info.custom_data) custom[k] = v;
  root["custom_data"] = custom;
  root["ros_distro"] = info.ros_distro;
  return YAML::Dump(root);
}

Status write_rosbag2_metadata(McapWriter& writer, const std::string& path, Rosbag2BagInfo info) {
  if (info.relative_file_path.empty()) info.relative_file_path = file_name(path);
  const std::string yaml = rosbag2_serialized_metadata(writer.schemas(), writer.channels(), writer.statistics(), info);
  return writer.write_metadata(kRosbag2MetadataName, {{kSerializedMetadataKey, yaml}});
}

}  // namespace mpar::bag
