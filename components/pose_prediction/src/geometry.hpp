// SPDX-License-Identifier: Apache-2.0
#pragma once

// SO(3)/SE(3) helpers of the predictor (internal). Errors are "left, decoupled": a 6-vector
// (dθ, dp) acts as R <- Exp(dθ) R, p <- p + dp, with dθ about the world axes.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mpar::pose_prediction::detail {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v);
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w);
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);
/// Exp of a body twist (w, v) on SE(3): the motion over unit time at that twist.
Eigen::Isometry3d se3_exp(const Vector6d& xi);
Vector6d se3_log(const Eigen::Isometry3d& T);
/// T_a + s * (T_b - T_a) along the screw from T_a to T_b, s in [0, 1].
Eigen::Isometry3d se3_interpolate(const Eigen::Isometry3d& T_a, const Eigen::Isometry3d& T_b, double s);

/// The left decoupled error (dθ, dp) with a = Exp(dθ) b, p_a = p_b + dp.
Vector6d pose_minus(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
Eigen::Isometry3d pose_plus(const Eigen::Isometry3d& T, const Vector6d& d);

/// The covariance of a frame rigidly attached to one whose (dθ, dp) covariance is `cov`, whose
/// origin lies `lever_world` (world coordinates) from the original origin: dp' = dp + dθ x lever.
Matrix6d shift_reference(const Matrix6d& cov, const Eigen::Vector3d& lever_world);

/// R is a rotation: orthonormal within 1e-6 and det +1.
bool is_rotation(const Eigen::Matrix3d& R);
bool all_finite(const Eigen::Isometry3d& T);

}  // namespace mpar::pose_prediction::detail
