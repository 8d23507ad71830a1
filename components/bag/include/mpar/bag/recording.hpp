// SPDX-License-Identifier: Apache-2.0
#pragma once
// A recording in rosbag2's (Jazzy) layout: one channel per topic with its ros2msg schema, the
// offered QoS and the RIHS01 type hash as metadata, and on close the `rosbag2` Metadata record,
// written through McapWriter. Middleware-free: the recorder node feeds it.

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mpar/bag/qos.hpp"
#include "mpar/bag/rosbag2_metadata.hpp"
#include "mpar/bag/status.hpp"
#include "mpar/bag/writer.hpp"

namespace mpar::bag {

class Recording {
 public:
  /// Opens `path` (truncating it). Invalid options throw; I/O errors return.
  Status open(const std::string& path, const WriterOptions& options);

  /// Adds a channel for `topic` with the schema of `type` ("pkg/msg/Type") from the message
  /// table. Adding a topic twice is a no-op; an unknown type is kInvalidArgument naming it.
  Status add_topic(const std::string& topic, const std::string& type, const std::vector<QosProfile>& offered);
  bool has_topic(const std::string& topic) const { return channels_.count(topic) != 0; }

  /// Appends one CDR message (encapsulation header included) of a topic added before.
  Status write(const std::string& topic, uint64_t log_time_ns, uint64_t publish_time_ns, const uint8_t* data,
               size_t size);

  /// Writes the `rosbag2` Metadata record (serialized_metadata) and closes the file. When the
  /// writer failed earlier, the file is still closed and that error returned.
  Status close();
  /// ros_distro and custom_data of the serialized metadata (default: jazzy, none).
  void set_bag_info(Rosbag2BagInfo info) { bag_info_ = std::move(info); }
  bool is_open() const { return writer_.is_open(); }
  const McapWriter& writer() const { return writer_; }

 private:
  struct Topic {
    uint16_t channel = 0;
    uint32_t sequence = 0;
  };
  McapWriter writer_;
  std::string path_;
  Rosbag2BagInfo bag_info_;
  std::map<std::string, uint16_t> schemas_;  // type -> schema id
  std::map<std::string, Topic> channels_;    // topic -> channel
};

}  // namespace mpar::bag
