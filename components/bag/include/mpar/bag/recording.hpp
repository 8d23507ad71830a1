#pragma once
// A recording in rosbag2's layout: one channel per topic with its ros2msg schema and the offered
// QoS as metadata, written through McapWriter. Middleware-free: the recorder node feeds it.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mpar/bag/qos.hpp"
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
  Status write(const std::string& topic, uint64_t log_time_ns, uint64_t publish_time_ns, const uint8_t* data, size_t size);

  Status close();
  bool is_open() const { return writer_.is_open(); }
  const McapWriter& writer() const { return writer_; }

 private:
  struct Topic {
    uint16_t channel = 0;
    uint32_t sequence = 0;
  };
  McapWriter writer_;
  std::map<std::string, uint16_t> schemas_;  // type -> schema id
  std::map<std::string, Topic> channels_;    // topic -> channel
};

}  // namespace mpar::bag
