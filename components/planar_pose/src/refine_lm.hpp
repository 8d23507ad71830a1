// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include <Eigen/Geometry>

namespace mpar::planar_pose::detail {

struct LmResult {
  Eigen::Isometry3d T_camera_object = Eigen::Isometry3d::Identity();
  double cost = 0.0;  ///< sum of squared pixel residuals, or of the Huber loss with huber_delta_px > 0
  int iterations = 0;
  bool finite = false;
};

/// Levenberg-Marquardt on the pixel reprojection error of `object` points seen at `pixels`
/// (ideal pinhole, intrinsics K), starting from `initial`. Update R <- exp([w]x) R, t <- t + v.
/// With `huber_delta_px` > 0 the loss of a point is Huber on its 2-D residual length e
/// (e^2 up to delta, 2 delta e - delta^2 beyond), minimised by reweighting (weight delta / e
/// beyond delta) in every iteration: a few corners that are pixels off pull the pose linearly,
/// not quadratically.
LmResult refine_pose_lm(const Eigen::Isometry3d& initial, const std::vector<Eigen::Vector3d>& object,
                        const std::vector<Eigen::Vector2d>& pixels, const Eigen::Matrix3d& K,
                        double huber_delta_px = 0.0, int max_iterations = 30);

/// The 2-D reprojection residual length of every point at pose T (infinity behind the camera).
std::vector<double> residual_lengths_px(const Eigen::Isometry3d& T_camera_object,
                                        const std::vector<Eigen::Vector3d>& object,
                                        const std::vector<Eigen::Vector2d>& pixels, const Eigen::Matrix3d& K);

}  // namespace mpar::planar_pose::detail
