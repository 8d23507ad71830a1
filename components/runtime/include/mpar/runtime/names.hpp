// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <string>

namespace mpar::rt {

/// Throws std::invalid_argument unless `ns` is an absolute ROS namespace ("/", "/robot1").
void validate_namespace(const std::string& ns);
/// Throws std::invalid_argument unless `name` is a valid ROS node name (no slashes).
void validate_node_name(const std::string& name);

/// Expands a topic name as ROS 2 does: absolute names stay, "~/x" is private to the node,
/// relative names are put under the namespace. Throws std::invalid_argument on invalid names.
std::string expand_topic_name(const std::string& name, const std::string& ns, const std::string& node_name);

/// Expands `name` and then applies the first remap rule whose expanded source equals it.
std::string resolve_topic_name(const std::string& name, const std::string& ns, const std::string& node_name,
                               const std::map<std::string, std::string>& remaps);

/// ROS 2 topic mangling: "/ns/camera/image_raw" -> "rt/ns/camera/image_raw".
std::string dds_topic_name(const std::string& resolved_name);

/// "/robot1" + "sim_rig" -> "/robot1/sim_rig".
std::string fully_qualified_node_name(const std::string& ns, const std::string& name);

}  // namespace mpar::rt
