// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/recording.hpp"

#include "mpar/bag/msg_definitions.hpp"
#include "mpar/bag/rosbag2_metadata.hpp"
#include "mpar/bag/type_hash.hpp"

namespace mpar::bag {

Status Recording::open(const std::string& path, const WriterOptions& options) {
  schemas_.clear();
  channels_.clear();
  path_ = path;
  return writer_.open(path, options);
}

Status Recording::add_topic(const std::string& topic, const std::string& type, const std::vector<QosProfile>& offered) {
  if (channels_.count(topic)) return Status::success();
  auto schema = schemas_.find(type);
  if (schema == schemas_.end()) {
    const auto text = full_schema_text(type);
    if (!text) {
      return Status::error(ErrorCode::kInvalidArgument, 0,
                           "topic '" + topic + "': type '" + type + "' has no ros2msg definition in the message table");
    }
    auto id = writer_.add_schema(type, "ros2msg", *text);
    if (!id.ok()) return id.status;
    schema = schemas_.emplace(type, id.value).first;
  }
  // rosbag2 (Iron and later) stores the RIHS01 hash beside the QoS; Jazzy readers expect both.
  const auto hash = type_hash(type);
  if (!hash) {
    return Status::error(ErrorCode::kInvalidArgument, 0,
                         "topic '" + topic + "': no RIHS01 type hash for '" + type + "'");
  }
  auto channel =
      writer_.add_channel(topic, schema->second, "cdr",
                          {{kOfferedQosProfilesKey, qos_profiles_to_yaml(offered)}, {kTopicTypeHashKey, *hash}});
  if (!channel.ok()) return channel.status;
  channels_[topic] = Topic{channel.value, 0};
  return Status::success();
}

Status Recording::write(const std::string& topic, uint64_t log_time_ns, uint64_t publish_time_ns, const uint8_t* data,
                        size_t size) {
  auto it = channels_.find(topic);
  if (it == channels_.end()) {
    return Status::error(ErrorCode::kInvalidArgument, 0, "topic '" + topic + "' was not added to the recording");
  }
  return writer_.write(it->second.channel, ++it->second.sequence, log_time_ns, publish_time_ns, data, size);
}

Status Recording::close() {
  // As rosbag2's writer does on close: the bag's metadata (counts, topics, QoS, hashes) as the
  // `rosbag2` Metadata record, after the last chunk so that it counts every message.
  Status s = writer_.flush_chunk();
  if (s.ok()) s = write_rosbag2_metadata(writer_, path_, bag_info_);
  Status c = writer_.close();
  return s.ok() ? c : s;
}

}  // namespace mpar::bag
