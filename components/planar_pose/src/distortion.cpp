// SPDX-License-Identifier: Apache-2.0
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <opencv2/calib3d.hpp>

#include "mpar/planar_pose/camera_info.hpp"

namespace mpar::planar_pose {
namespace {

cv::Matx33d to_cv(const Eigen::Matrix3d& k) {
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = k(r, c);
  return out;
}

std::vector<cv::Point2d> to_cv(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<cv::Point2d> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.emplace_back(p.x(), p.y());
  return out;
}

std::vector<Eigen::Vector2d> to_eigen(const std::vector<cv::Point2d>& pts) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.emplace_back(p.x, p.y);
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> undistort_pixels(const CameraInfo& camera, const std::vector<Eigen::Vector2d>& pixels) {
  if (!camera.has_distortion() || pixels.empty()) return pixels;
  const cv::Matx33d k = to_cv(camera.K);
  const std::vector<cv::Point2d> src = to_cv(pixels);
  std::vector<cv::Point2d> dst;
  if (camera.distortion_model == "equidistant") {
    cv::fisheye::undistortPoints(src, dst, k, camera.D, cv::noArray(), k);
  } else {
    // The default 5 iterations leave ~0.1 px on strong lenses; iterate to convergence.
    cv::undistortPoints(src, dst, k, camera.D, cv::noArray(), k,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  }
  return to_eigen(dst);
}

std::vector<Eigen::Vector2d> distort_pixels(const CameraInfo& camera, const std::vector<Eigen::Vector2d>& ideal) {
  if (!camera.has_distortion() || ideal.empty()) return ideal;
  const cv::Matx33d k = to_cv(camera.K);
  const Eigen::Matrix3d k_inv = camera.K.inverse();
  std::vector<cv::Point2d> dst;
  if (camera.distortion_model == "equidistant") {
    std::vector<cv::Point2d> normalised;
    for (const auto& p : ideal) {
      const Eigen::Vector3d n = k_inv * p.homogeneous();
      normalised.emplace_back(n.x() / n.z(), n.y() / n.z());
    }
    cv::fisheye::distortPoints(normalised, dst, k, camera.D);
  } else {
    std::vector<cv::Point3d> rays;
    for (const auto& p : ideal) {
      const Eigen::Vector3d n = k_inv * p.homogeneous();
      rays.emplace_back(n.x() / n.z(), n.y() / n.z(), 1.0);
    }
    cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, camera.D, dst);
  }
  return to_eigen(dst);
}

}  // namespace mpar::planar_pose
