#pragma once

#include <vector>

#include <Eigen/Geometry>

namespace mpar::planar_pose::detail {

struct LmResult {
  Eigen::Isometry3d T_camera_object = Eigen::Isometry3d::Identity();
  double cost = 0.0;  ///< sum of squared pixel residuals
  int iterations = 0;
  bool finite = false;
};

/// Levenberg-Marquardt on the pixel reprojection error of `object` points seen at `pixels`
/// (ideal pinhole, intrinsics K), starting from `initial`. Update R <- exp([w]x) R, t <- t + v.
LmResult refine_pose_lm(const Eigen::Isometry3d& initial, const std::vector<Eigen::Vector3d>& object,
                        const std::vector<Eigen::Vector2d>& pixels, const Eigen::Matrix3d& K, int max_iterations = 30);

}  // namespace mpar::planar_pose::detail
