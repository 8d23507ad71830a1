// SPDX-License-Identifier: Apache-2.0
#include "refine_lm.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace mpar::planar_pose::detail {
namespace {

// Huber loss of a residual of squared length e2 (plain e2 when delta <= 0).
double loss(double e2, double delta) {
  if (delta <= 0.0 || e2 <= delta * delta) return e2;
  return 2.0 * delta * std::sqrt(e2) - delta * delta;
}

double cost_of(const Eigen::Isometry3d& T, const std::vector<Eigen::Vector3d>& object,
               const std::vector<Eigen::Vector2d>& pixels, const Eigen::Matrix3d& K, double delta) {
  double cost = 0.0;
  for (std::size_t i = 0; i < object.size(); ++i) {
    const Eigen::Vector3d q = K * (T * object[i]);
    if (!(q.z() > 0.0)) return std::numeric_limits<double>::infinity();
    cost += loss((q.head<2>() / q.z() - pixels[i]).squaredNorm(), delta);
  }
  return cost;
}

}  // namespace

LmResult refine_pose_lm(const Eigen::Isometry3d& initial, const std::vector<Eigen::Vector3d>& object,
                        const std::vector<Eigen::Vector2d>& pixels, const Eigen::Matrix3d& K, double huber_delta_px,
                        int max_iterations) {
  const double delta = huber_delta_px;
  LmResult out;
  out.T_camera_object = initial;
  out.cost = cost_of(initial, object, pixels, K, delta);
  if (!std::isfinite(out.cost) || object.size() != pixels.size() || object.size() < 3) return out;
  double lambda = 1e-3;
  for (int it = 0; it < max_iterations; ++it) {
    out.iterations = it + 1;
    Eigen::Matrix<double, 6, 6> jtj = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> jtr = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < object.size(); ++i) {
      const Eigen::Vector3d p = out.T_camera_object * object[i];
      const Eigen::Vector3d q = K * p;
      const double u = q.x() / q.z(), v = q.y() / q.z();
      // d(u,v)/dp for u = (K p)_0 / (K p)_2 with K's last row (0 0 1).
      Eigen::Matrix<double, 2, 3> dpi;
      dpi.row(0) = (K.row(0) - u * K.row(2)) / p.z();
      dpi.row(1) = (K.row(1) - v * K.row(2)) / p.z();
      // p = R X + t; rotation perturbation on the left: dp/dw = -[R X]x, dp/dv = I.
      const Eigen::Vector3d rx = out.T_camera_object.linear() * object[i];
      Eigen::Matrix3d skew;
      skew << 0, -rx.z(), rx.y(), rx.z(), 0, -rx.x(), -rx.y(), rx.x(), 0;
      Eigen::Matrix<double, 2, 6> j;
      j.leftCols<3>() = -dpi * skew;
      j.rightCols<3>() = dpi;
      const Eigen::Vector2d r(u - pixels[i].x(), v - pixels[i].y());
      // Iteratively reweighted: the Huber weight of this point at the current pose.
      const double e = r.norm();
      const double w = (delta > 0.0 && e > delta) ? delta / e : 1.0;
      jtj += w * j.transpose() * j;
      jtr += w * j.transpose() * r;
    }
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Eigen::Matrix<double, 6, 6> a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      const Eigen::Matrix<double, 6, 1> step = a.ldlt().solve(-jtr);
      if (!step.allFinite()) break;
      Eigen::Isometry3d candidate = out.T_camera_object;
      const double angle = step.head<3>().norm();
      if (angle > 0.0) {
        candidate.linear() = Eigen::AngleAxisd(angle, step.head<3>() / angle).toRotationMatrix() * candidate.linear();
      }
      candidate.translation() += step.tail<3>();
      const double cost = cost_of(candidate, object, pixels, K, delta);
      if (cost < out.cost) {
        const double gain = out.cost - cost;
        out.T_camera_object = candidate;
        out.cost = cost;
        lambda = std::max(lambda * 0.3, 1e-12);
        improved = true;
        if (gain <= 1e-14 * (1.0 + cost) || step.norm() < 1e-13) {
          out.finite = out.T_camera_object.matrix().allFinite();
          return out;
        }
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  // Re-orthonormalise: many small rotation updates accumulate rounding.
  const Eigen::Quaterniond q(out.T_camera_object.linear());
  out.T_camera_object.linear() = q.normalized().toRotationMatrix();
  out.finite = out.T_camera_object.matrix().allFinite();
  return out;
}

std::vector<double> residual_lengths_px(const Eigen::Isometry3d& T_camera_object,
                                        const std::vector<Eigen::Vector3d>& object,
                                        const std::vector<Eigen::Vector2d>& pixels, const Eigen::Matrix3d& K) {
  std::vector<double> out(object.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < object.size() && i < pixels.size(); ++i) {
    const Eigen::Vector3d q = K * (T_camera_object * object[i]);
    if (q.z() > 0.0) out[i] = (q.head<2>() / q.z() - pixels[i]).norm();
  }
  return out;
}

}  // namespace mpar::planar_pose::detail
