// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <Eigen/Geometry>

namespace mpar::planar_pose {

/// Static transform of the rig calibration, e.g. T_camera_projector.
struct RigExtrinsics {
  std::string parent_frame = "camera_optical_frame";
  std::string child_frame = "projector_optical_frame";
  /// Maps child-frame coordinates into the parent frame.
  Eigen::Isometry3d T_parent_child = Eigen::Isometry3d::Identity();
};

/// Loads
///   rig_extrinsics:
///     parent_frame: camera_optical_frame
///     child_frame: projector_optical_frame
///     translation_m: [x, y, z]          # child origin in parent
///     rotation_xyzw: [qx, qy, qz, qw]   # child axes in parent, |q| within 1e-3 of 1
/// Unknown or missing keys, non-finite values, bad quaternion norm: std::invalid_argument.
RigExtrinsics load_rig_extrinsics(const std::string& path);
RigExtrinsics parse_rig_extrinsics(const std::string& yaml_text, const std::string& source);

}  // namespace mpar::planar_pose
