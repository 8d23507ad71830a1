// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace mpar::render {

/// Pinhole intrinsics in the OpenCV convention: u = fx * x / z + cx, v = fy * y / z + cy with the
/// optical frame x right, y down, z forward, and pixel i covering [i - 0.5, i + 0.5].
struct PinholeIntrinsics {
  double fx = 500.0;
  double fy = 500.0;
  double cx = 319.5;
  double cy = 239.5;
  int width = 640;
  int height = 480;
  double near_m = 0.05;  ///< near clipping distance along z
  double far_m = 20.0;   ///< far clipping distance along z

  Eigen::Matrix3d K() const;
  /// Every violated rule, each prefixed with `key_prefix` (e.g. "rgb_camera.").
  std::vector<std::string> violations(const std::string& key_prefix) const;
};

/// Projects a point of the camera frame; nullopt if it is not in front of the camera (z <= 0).
std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& intrinsics, const Eigen::Vector3d& p_camera);

/// Unit ray direction in the camera frame through pixel (u, v) (OpenCV convention).
Eigen::Vector3d pixel_ray(const PinholeIntrinsics& intrinsics, const Eigen::Vector2d& uv);

/// OpenGL clip-from-camera matrix for an OpenCV optical frame such that window row v is image row
/// v (so glReadPixels rows come out top-first, as cv::Mat rows) and pixel centres match OpenCV.
Eigen::Matrix4d gl_clip_from_camera(const PinholeIntrinsics& intrinsics);

/// Pose of an optical frame at `eye` looking at `target` with image "up" (-y) towards `up`.
/// Returns T_world_camera. Throws std::invalid_argument if eye == target or up is parallel.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

}  // namespace mpar::render
