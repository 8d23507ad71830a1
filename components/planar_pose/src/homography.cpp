// SPDX-License-Identifier: Apache-2.0
#include "mpar/planar_pose/homography.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace mpar::planar_pose {
namespace {

// Similarity that moves the centroid to 0 and the mean distance to sqrt(2).
std::optional<Eigen::Matrix3d> hartley_normaliser(const std::vector<Eigen::Vector2d>& pts) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : pts) centroid += p;
  centroid /= static_cast<double>(pts.size());
  double mean_distance = 0.0;
  for (const auto& p : pts) mean_distance += (p - centroid).norm();
  mean_distance /= static_cast<double>(pts.size());
  if (!(mean_distance > 0.0) || !std::isfinite(mean_distance)) return std::nullopt;
  const double s = std::sqrt(2.0) / mean_distance;
  Eigen::Matrix3d t;
  t << s, 0, -s * centroid.x(), 0, s, -s * centroid.y(), 0, 0, 1;
  return t;
}

}  // namespace

std::optional<Eigen::Matrix3d> estimate_homography_dlt(const std::vector<Eigen::Vector2d>& src,
                                                       const std::vector<Eigen::Vector2d>& dst) {
  const std::size_t n = src.size();
  if (n < 4 || dst.size() != n) return std::nullopt;
  for (std::size_t i = 0; i < n; ++i) {
    if (!src[i].allFinite() || !dst[i].allFinite()) return std::nullopt;
  }
  const auto t_src = hartley_normaliser(src);
  const auto t_dst = hartley_normaliser(dst);
  if (!t_src || !t_dst) return std::nullopt;

  // Two rows of A h = 0 per correspondence, from dst x (H src) = 0. With 4 points A is 8x9: a
  // zero row makes it square so that all 9 singular values exist (the null space is unchanged).
  Eigen::Matrix<double, Eigen::Dynamic, 9> a =
      Eigen::Matrix<double, Eigen::Dynamic, 9>::Zero(static_cast<Eigen::Index>(std::max<std::size_t>(2 * n, 9)), 9);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d s = *t_src * src[i].homogeneous();
    const Eigen::Vector3d d = *t_dst * dst[i].homogeneous();
    const Eigen::Index r = static_cast<Eigen::Index>(2 * i);
    a.row(r) << -s.x(), -s.y(), -1.0, 0.0, 0.0, 0.0, d.x() * s.x(), d.x() * s.y(), d.x();
    a.row(r + 1) << 0.0, 0.0, 0.0, -s.x(), -s.y(), -1.0, d.y() * s.x(), d.y() * s.y(), d.y();
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 9>> svd(a, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> sv = svd.singularValues();
  // A one-dimensional null space needs the second-smallest singular value clearly above zero.
  if (!(sv(7) > 1e-9 * sv(0))) return std::nullopt;
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Eigen::Matrix3d h_norm;
  h_norm << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  Eigen::Matrix3d out = t_dst->inverse() * h_norm * *t_src;
  const double norm = out.norm();
  if (!(norm > 0.0) || !out.allFinite()) return std::nullopt;
  out /= norm;
  if (std::abs(out.determinant()) < 1e-15) return std::nullopt;
  return out;
}

std::optional<Eigen::Isometry3d> decompose_homography(const Eigen::Matrix3d& H_image_board, const Eigen::Matrix3d& K,
                                                      const Eigen::Vector2d& point_in_front_board) {
  if (!H_image_board.allFinite() || !K.allFinite()) return std::nullopt;
  // Eq. 3: [R1^ R2^ t^] = K^-1 H.
  Eigen::Matrix3d m = K.inverse() * H_image_board;
  if (m.row(2).dot(point_in_front_board.homogeneous()) < 0.0) m = -m;
  const Eigen::Vector3d r1 = m.col(0), r2 = m.col(1), t_hat = m.col(2);
  const double n1 = r1.norm(), n2 = r2.norm();
  if (!(n1 > 0.0) || !(n2 > 0.0)) return std::nullopt;
  // Columns are brought to unit scale before the cross product so that eq. 4 orthonormalises
  // three equally weighted columns; the scale is the geometric mean of the two norms (with
  // noise-free data n1 = n2 and this is the paper's t = t^ / ||R1^||).
  const double scale = std::sqrt(n1 * n2);
  const Eigen::Vector3d c1 = r1 / scale, c2 = r2 / scale;
  Eigen::Matrix3d q;
  q.col(0) = c1;
  q.col(1) = c2;
  q.col(2) = c1.cross(c2);
  // Eq. 4-5: nearest rotation via SVD, with det fixed to +1.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(q, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (u * v.transpose()).determinant();
  Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
  T_camera_board.linear() = u * d * v.transpose();
  T_camera_board.translation() = t_hat / scale;
  if (!T_camera_board.matrix().allFinite()) return std::nullopt;
  return T_camera_board;
}

}  // namespace mpar::planar_pose
