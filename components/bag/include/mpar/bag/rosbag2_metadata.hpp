// SPDX-License-Identifier: Apache-2.0
#pragma once
// The `rosbag2` Metadata record that rosbag2 (Jazzy) writes into every MCAP file: one entry
// `serialized_metadata` holding the bag's rosbag2_storage::BagMetadata as YAML (version 9), which
// `ros2 bag info` / rosbag2's reader read back. Built from what the writer has recorded.

#include <map>
#include <string>
#include <vector>

#include "mpar/bag/records.hpp"
#include "mpar/bag/status.hpp"

namespace mpar::bag {

class McapWriter;

inline constexpr const char* kRosbag2MetadataName = "rosbag2";
inline constexpr const char* kSerializedMetadataKey = "serialized_metadata";
/// Channel metadata keys rosbag2 writes (and reads) per topic.
inline constexpr const char* kOfferedQosProfilesKey = "offered_qos_profiles";
inline constexpr const char* kTopicTypeHashKey = "topic_type_hash";
/// BagMetadata version of rosbag2 Jazzy (named QoS policies, type_description_hash, ros_distro).
inline constexpr int kRosbag2MetadataVersion = 9;

/// What the MCAP records do not say about the bag.
struct Rosbag2BagInfo {
  std::string relative_file_path;  ///< the file's name as rosbag2 stores it (no directory)
  std::string ros_distro = "jazzy";
  std::map<std::string, std::string> custom_data;
};

/// BagMetadata YAML as rosbag2's MCAP storage emits it (yaml-cpp, keys in rosbag2's order):
/// version, storage_identifier (mcap), duration, starting_time, message_count,
/// topics_with_message_count (topic_metadata: name, type, serialization_format,
/// offered_qos_profiles as named policies, type_description_hash; message_count),
/// compression_format/mode ("": MCAP chunk compression is the storage's own), relative_file_paths,
/// files, custom_data, ros_distro. Channels in id order; a channel's QoS metadata in either rosbag2
/// style (numeric Humble/Iron or named Jazzy) is written in the named style.
std::string rosbag2_serialized_metadata(const std::vector<Schema>& schemas, const std::vector<Channel>& channels,
                                        const Statistics& statistics, const Rosbag2BagInfo& info);

/// Writes the `rosbag2` Metadata record for everything `writer` has recorded so far (call it just
/// before close()). `path` is the file's path (its last component is stored).
Status write_rosbag2_metadata(McapWriter& writer, const std::string& path, Rosbag2BagInfo info = {});

}  // namespace mpar::bag
