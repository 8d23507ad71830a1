// SPDX-License-Identifier: Apache-2.0
#include "geometry.hpp"

#include <cmath>

namespace mpar::pose_prediction::detail {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

namespace {
// V(w) of the SE(3) exponential (p = V v) and its inverse, with series near zero.
Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& w) {
  const double a = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(a)) / (a * a) * W + (a - std::sin(a)) / (a * a * a) * W * W;
}
}  // namespace

Eigen::Isometry3d se3_exp(const Vector6d& xi) {
  const Eigen::Vector3d w = xi.head<3>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3_exp(w);
  T.translation() = left_jacobian(w) * xi.tail<3>();
  return T;
}

Vector6d se3_log(const Eigen::Isometry3d& T) {
  Vector6d xi;
  const Eigen::Vector3d w = so3_log(T.linear());
  xi.head<3>() = w;
  xi.tail<3>() = left_jacobian(w).inverse() * T.translation();
  return xi;
}

Eigen::Isometry3d se3_interpolate(const Eigen::Isometry3d& T_a, const Eigen::Isometry3d& T_b, double s) {
  return T_a * se3_exp(s * se3_log(T_a.inverse() * T_b));
}

Vector6d pose_minus(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  Vector6d d;
  d.head<3>() = so3_log(a.linear() * b.linear().transpose());
  d.tail<3>() = a.translation() - b.translation();
  return d;
}

Eigen::Isometry3d pose_plus(const Eigen::Isometry3d& T, const Vector6d& d) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = so3_exp(d.head<3>()) * T.linear();
  out.translation() = T.translation() + d.tail<3>();
  return out;
}

Matrix6d shift_reference(const Matrix6d& cov, const Eigen::Vector3d& lever_world) {
  Matrix6d J = Matrix6d::Identity();
  J.block<3, 3>(3, 0) = -skew(lever_world);
  return J * cov * J.transpose();
}

bool is_rotation(const Eigen::Matrix3d& R) {
  if (!R.allFinite()) return false;
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 && R.determinant() > 0.0;
}

bool all_finite(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

}  // namespace mpar::pose_prediction::detail
