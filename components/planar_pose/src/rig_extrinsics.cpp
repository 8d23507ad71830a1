// SPDX-License-Identifier: Apache-2.0
#include "mpar/planar_pose/rig_extrinsics.hpp"

#include <cmath>

#include "mpar/planar_pose/yaml_reader.hpp"

namespace mpar::planar_pose {

RigExtrinsics parse_rig_extrinsics(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = detail::load_yaml_text(yaml_text, source);
  detail::YamlReader reader(source);
  RigExtrinsics out;
  if (reader.check_map(root, "", {"rig_extrinsics"})) {
    const YAML::Node node = root["rig_extrinsics"];
    const std::string path = "rig_extrinsics";
    if (!node.IsDefined()) {
      reader.error(path, "required");
    } else if (reader.check_map(node, path, {"parent_frame", "child_frame", "translation_m", "rotation_xyzw"})) {
      if (auto v = reader.text(node, path, "parent_frame")) out.parent_frame = *v;
      if (auto v = reader.text(node, path, "child_frame")) out.child_frame = *v;
      if (out.parent_frame.empty()) reader.error(path + ".parent_frame", "must not be empty");
      if (out.child_frame.empty()) reader.error(path + ".child_frame", "must not be empty");
      if (!out.parent_frame.empty() && out.parent_frame == out.child_frame) {
        reader.error(path + ".child_frame", "must differ from parent_frame");
      }
      const auto t = reader.numbers(node, path, "translation_m", 3);
      const auto q = reader.numbers(node, path, "rotation_xyzw", 4);
      if (t) out.T_parent_child.translation() = Eigen::Vector3d((*t)[0], (*t)[1], (*t)[2]);
      if (q) {
        Eigen::Quaterniond quat((*q)[3], (*q)[0], (*q)[1], (*q)[2]);
        if (std::abs(quat.norm() - 1.0) > 1e-3) {
          reader.error(path + ".rotation_xyzw", "must be a unit quaternion (norm " + std::to_string(quat.norm()) + ")");
        } else {
          out.T_parent_child.linear() = quat.normalized().toRotationMatrix();
        }
      }
    }
  }
  reader.finish();
  return out;
}

RigExtrinsics load_rig_extrinsics(const std::string& path) {
  return parse_rig_extrinsics(detail::read_text_file(path), path);
}

}  // namespace mpar::planar_pose
