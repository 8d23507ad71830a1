// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mpar::rt {

/// A message in its wire form: the CDR encapsulation header (4 bytes) and the CDR body, exactly
/// as DDS carries it and rosbag2 stores it. Recorders and players move these without knowing
/// the type; a typed subscription in the same process gets them deserialised.
struct SerializedMessage {
  std::vector<std::uint8_t> data;
};

/// ROS 2 type name -> DDS type name: "sensor_msgs/msg/Image" -> "sensor_msgs::msg::dds_::Image_".
/// Throws std::invalid_argument unless the name is "pkg/msg/Type".
std::string dds_type_name(const std::string& ros_type);
/// The inverse; nullopt for a DDS type name that is not a mangled ROS 2 message type.
std::optional<std::string> ros_type_name(const std::string& dds_type);

}  // namespace mpar::rt
