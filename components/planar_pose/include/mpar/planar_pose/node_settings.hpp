// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <mpar/params/param_table.hpp>

namespace mpar::planar_pose {

/// The planar_pose node's own parameters (files, frames, the camera_info hold); the pose core's
/// are PoseSettings. Middleware-free so that the README table test needs no node.
struct PlanarPoseNodeSettings {
  std::string tag_map_file = "params/tag_map_wall.yaml";  ///< tag map (share-relative or absolute)
  /// camera -> projector extrinsic file; empty = from tf_static camera_frame -> projector_frame.
  std::string extrinsics_file;
  std::string camera_frame = "camera_optical_frame";
  std::string projector_frame = "projector_optical_frame";
  /// How long detections wait for the camera_info of their stamp before the newest is used
  /// (0 = no hold).
  double camera_info_wait_s = 0.2;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "planar_pose node settings") const;
};

/// The parameter table of PlanarPoseNodeSettings (all read at start-up).
const params::Table<PlanarPoseNodeSettings>& planar_pose_node_parameters();

}  // namespace mpar::planar_pose
