// SPDX-License-Identifier: Apache-2.0
#pragma once
// ros2msg schema texts of MPAR's message set (docs/wire_contract.md), field for field as the ROS 2 packages.

#include <optional>
#include <string>
#include <vector>

namespace mpar::bag {

/// The .msg text of one type, keyed "pkg/msg/Type" or "pkg/Type"; nullopt if not in the table.
std::optional<std::string> msg_text(const std::string& type_name);

/// Every type in the table as "pkg/msg/Type".
std::vector<std::string> known_msg_types();

/// Complete definition in rosbag2's ros2msg layout: the type's text, then for each dependency
/// (depth first, each once) "\n", 80 '=', "\nMSG: pkg/Type\n" and its text. nullopt if the type
/// or one of its dependencies is unknown.
std::optional<std::string> full_schema_text(const std::string& type_name);

}  // namespace mpar::bag
