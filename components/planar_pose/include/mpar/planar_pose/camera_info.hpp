// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mpar::planar_pose {

/// Pinhole camera (or projector, as an inverse camera) as in sensor_msgs/CameraInfo.
struct CameraInfo {
  std::string camera_name;
  int width_px = 0;
  int height_px = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  /// "plumb_bob" (5 coefficients, or none), "rational_polynomial" (8), "equidistant" (4).
  std::string distortion_model = "plumb_bob";
  std::vector<double> D;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();

  /// True when a distortion coefficient is not zero (false when all are zero or there are none).
  bool has_distortion() const;
  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "camera_info") const;
};

/// Loads a ROS camera_info YAML (camera_calibration_parsers layout). Unknown keys, missing
/// required keys, rows*cols != data size, zero or negative focal length etc. are errors.
CameraInfo load_camera_info(const std::string& path);
CameraInfo parse_camera_info(const std::string& yaml_text, const std::string& source);

/// Pixels with the lens distortion removed, still in pixels of K (ideal pinhole image).
/// Exact inverse of the model up to 1e-9 relative (iterative for plumb_bob/rational).
std::vector<Eigen::Vector2d> undistort_pixels(const CameraInfo& camera, const std::vector<Eigen::Vector2d>& pixels);
/// Applies the lens distortion to ideal pinhole pixels.
std::vector<Eigen::Vector2d> distort_pixels(const CameraInfo& camera, const std::vector<Eigen::Vector2d>& ideal);

}  // namespace mpar::planar_pose
