// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace mpar::planar_pose {

/// The paper's eq. 2: H with lambda * dst = H * src (homogeneous), by the normalised DLT
/// (Hartley: each point set shifted to its centroid and scaled to mean distance sqrt(2)) solved
/// by SVD, h = right singular vector of the smallest singular value. H is scaled to ||H||_F = 1.
/// nullopt for fewer than 4 points, size mismatch, non-finite input or a degenerate
/// (e.g. collinear) configuration.
std::optional<Eigen::Matrix3d> estimate_homography_dlt(const std::vector<Eigen::Vector2d>& src,
                                                       const std::vector<Eigen::Vector2d>& dst);

/// The paper's eq. 3-5: from H_image_board (board z = 0 plane to ideal pixels) and K, the
/// transform T_camera_board (the paper's T_w^c). The sign of H is chosen so that
/// `point_in_front_board` (any observed board point) has positive depth. nullopt if degenerate.
std::optional<Eigen::Isometry3d> decompose_homography(const Eigen::Matrix3d& H_image_board, const Eigen::Matrix3d& K,
                                                      const Eigen::Vector2d& point_in_front_board);

}  // namespace mpar::planar_pose
