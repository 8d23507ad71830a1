// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/occlusion.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace mpar::projection_check {
namespace {

// Distance along the unit ray `dir` from `o` to triangle (a, b, c), Moller-Trumbore; nullopt on a miss.
std::optional<double> hit_distance(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-12) return std::nullopt;  // parallel to the triangle's plane
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = dir.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(q) * inv;
  if (t <= 0.0) return std::nullopt;
  return t;
}

}  // namespace

std::optional<std::string> blocked_by(const std::vector<Occluder>& occluders, const Eigen::Vector3d& from_m,
                                      const Eigen::Vector3d& to_m, double tolerance_m) {
  const Eigen::Vector3d d = to_m - from_m;
  const double length = d.norm();
  if (!(length > tolerance_m)) return std::nullopt;
  const Eigen::Vector3d dir = d / length;
  double nearest = length - tolerance_m;
  std::optional<std::string> name;
  for (const Occluder& o : occluders) {
    const auto& v = o.triangle_corners_m;
    for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
      const auto t = hit_distance(from_m, dir, v[i], v[i + 1], v[i + 2]);
      if (t && *t < nearest) {
        nearest = *t;
        name = o.name;
      }
    }
  }
  return name;
}

}  // namespace mpar::projection_check
