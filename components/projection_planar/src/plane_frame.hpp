// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace mpar::projection_planar::detail {

struct PlaneFit {
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;  ///< unit, sign arbitrary
  double max_distance_m = 0.0;
};

/// Least-squares plane; nullopt when the points do not span a plane (collinear / coincident).
std::optional<PlaneFit> fit_plane(const std::vector<Eigen::Vector3d>& points);

/// Frame with z = normal, x = world x projected into the plane (world y if x is nearly the
/// normal), origin = world origin projected into the plane: identity for the plane z = 0 with
/// normal +z.
Eigen::Isometry3d plane_frame(const Eigen::Vector3d& normal, const Eigen::Vector3d& point_on_plane);

}  // namespace mpar::projection_planar::detail
