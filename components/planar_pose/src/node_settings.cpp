// SPDX-License-Identifier: Apache-2.0
#include "mpar/planar_pose/node_settings.hpp"

namespace mpar::planar_pose {

const params::Table<PlanarPoseNodeSettings>& planar_pose_node_parameters() {
  using S = PlanarPoseNodeSettings;
  static const params::Table<S> table = {
      params::field("tag_map_file", &S::tag_map_file, "", "tag map YAML: ids, sizes and world poses of the tags"),
      params::field("extrinsics_file", &S::extrinsics_file, "",
                    "camera -> projector extrinsic YAML; empty = from tf_static camera_frame -> projector_frame"),
      params::field("camera_frame", &S::camera_frame, "", "child frame of the world -> camera transform on tf"),
      params::field("projector_frame", &S::projector_frame, "", "projector frame looked up on tf_static"),
      params::field("camera_info_wait_s", &S::camera_info_wait_s, "s",
                    "detections wait this long for the camera_info of their stamp, then use the newest (0 = no hold)")
          .range(0.0, 10.0),
  };
  return table;
}

void PlanarPoseNodeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(planar_pose_node_parameters(), *this);
  if (tag_map_file.empty()) errors.push_back("tag_map_file = \"\": must name a tag map file");
  if (camera_frame.empty()) errors.push_back("camera_frame = \"\": must not be empty");
  if (projector_frame.empty()) errors.push_back("projector_frame = \"\": must not be empty");
  params::throw_if_any(source, errors);
}

}  // namespace mpar::planar_pose
