// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "mpar/planar_pose/camera_info.hpp"
#include "mpar/planar_pose/pose_estimator.hpp"
#include "mpar/planar_pose/tag_map.hpp"

namespace mpar::planar_pose::testing {

/// Camera at `distance_m` from `target` on the +z side of the wall, rotated by `yaw_rad` about
/// world y and `pitch_rad` about world x, looking at the target, image x roughly along world x.
Eigen::Isometry3d look_at_wall(double distance_m, double yaw_rad, double pitch_rad,
                               const Eigen::Vector3d& target = Eigen::Vector3d::Zero());

/// Tag corners seen by `camera` at T_world_camera, with the camera's distortion applied and
/// N(0, noise_px) added; tags with a corner outside the image are left out.
std::vector<TagObservation> observe(const TagMap& map, const CameraInfo& camera,
                                    const Eigen::Isometry3d& T_world_camera, double noise_px, std::mt19937& rng);

/// Largest wall-plane (z = 0) error over a grid of wall points x in [-0.5, 0.5] m, y in
/// [-0.3, 0.3] m (the poster and the content around it): each point is imaged with the true pose
/// and cast back onto the wall with the estimated one. This is the error a projector at the
/// camera would make there, the quantity the product cares about.
double wall_transfer_error_m(const Eigen::Isometry3d& T_world_camera_estimated,
                             const Eigen::Isometry3d& T_world_camera_true, const CameraInfo& camera);

CameraInfo test_camera();  ///< 1280x720, f = 1000 px, no distortion
double rotation_error_rad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace mpar::planar_pose::testing
