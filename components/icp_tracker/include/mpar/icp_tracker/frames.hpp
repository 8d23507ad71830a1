// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>

namespace mpar::icp {

/// Depth-camera pose from a tag-based RGB-camera pose and the rig's extrinsics (docs/frames.md):
/// T_world_depth = T_world_camera · T_camera_depth.
inline Eigen::Isometry3d T_world_depth_from_camera(const Eigen::Isometry3d& T_world_camera,
                                                   const Eigen::Isometry3d& T_camera_depth) {
  return T_world_camera * T_camera_depth;
}

/// Projector pose from the registered depth pose — the paper's T_w^p = T_c^p T_d^c T_w^d written
/// in our convention: T_world_projector = T_world_depth · T_camera_depth⁻¹ · T_camera_projector.
inline Eigen::Isometry3d T_world_projector_from_depth(const Eigen::Isometry3d& T_world_depth,
                                                      const Eigen::Isometry3d& T_camera_depth,
                                                      const Eigen::Isometry3d& T_camera_projector) {
  return T_world_depth * T_camera_depth.inverse() * T_camera_projector;
}

/// RGB-camera pose from the registered depth pose: T_world_camera = T_world_depth · T_camera_depth⁻¹.
inline Eigen::Isometry3d T_world_camera_from_depth(const Eigen::Isometry3d& T_world_depth,
                                                   const Eigen::Isometry3d& T_camera_depth) {
  return T_world_depth * T_camera_depth.inverse();
}

}  // namespace mpar::icp
