// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/bim_model/bim_model.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>

namespace mpar::bim {

struct SurfacePoint {
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< closest point on the surface
  double distance_m = 0.0;
  std::string surface;  ///< name of the mesh it lies on
};

/// Closest point of the model's triangles (of the mesh named `surface` only, when not empty) to
/// `p_world`; nullopt if there is no such mesh. Brute force: meant for checks of a few hundred
/// planned features, not for per-frame correspondence search.
std::optional<SurfacePoint> closest_surface_point(const BimModel& model, const Eigen::Vector3d& p_world,
                                                  const std::string& surface = "");

/// Closest point to p on triangle (a, b, c).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c);

}  // namespace mpar::bim
