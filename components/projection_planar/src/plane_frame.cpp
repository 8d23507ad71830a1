// SPDX-License-Identifier: Apache-2.0
#include "plane_frame.hpp"

#include <Eigen/SVD>

namespace mpar::projection_planar::detail {

std::optional<PlaneFit> fit_plane(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return std::nullopt;
  PlaneFit fit;
  fit.centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) fit.centroid += p;
  fit.centroid /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) centred.col(static_cast<Eigen::Index>(i)) = points[i] - fit.centroid;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullU);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv(1) > 1e-9 * std::max(1.0, sv(0)))) return std::nullopt;
  fit.normal = svd.matrixU().col(2);
  for (const auto& p : points)
    fit.max_distance_m = std::max(fit.max_distance_m, std::abs(fit.normal.dot(p - fit.centroid)));
  return fit;
}

Eigen::Isometry3d plane_frame(const Eigen::Vector3d& normal, const Eigen::Vector3d& point_on_plane) {
  const Eigen::Vector3d z = normal.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
  if (x.norm() < 0.5) x = Eigen::Vector3d::UnitY() - z * z.y();
  x.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = z * z.dot(point_on_plane);
  return T;
}

}  // namespace mpar::projection_planar::detail
