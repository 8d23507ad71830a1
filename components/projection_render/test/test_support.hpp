// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "mpar/projection_planar/fail_safe.hpp"
#include "mpar/renderer/camera_model.hpp"
#include "mpar/renderer/mesh.hpp"

namespace mpar::projection_render::test {

/// The rig's short-throw projector (params/sim_rig.yaml truth).
inline render::PinholeIntrinsics rig_projector() {
  render::PinholeIntrinsics k;
  k.width = 1920;
  k.height = 1080;
  k.fx = 1536.0;
  k.fy = 1536.0;
  k.cx = 960.0;
  k.cy = 880.0;
  k.near_m = 0.1;
  k.far_m = 10.0;
  return k;
}

/// Wall z = 0 facing +z (3 m x 2 m, albedo 0.85) and a 0.2 m cube standing out of it at x = 0.3.
inline std::vector<render::Mesh> wall_and_box() {
  std::vector<render::Mesh> model;
  model.push_back(render::make_rectangle("wall", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                         Eigen::Vector3d::UnitY(), Eigen::Vector2d(3.0, 2.0)));
  model.back().albedo_rgb = Eigen::Vector3f(0.85F, 0.85F, 0.85F);
  model.push_back(render::make_box("box", Eigen::Vector3d(0.3, 0.0, 0.1), Eigen::Matrix3d::Identity(),
                                   Eigen::Vector3d(0.2, 0.2, 0.2)));
  return model;
}

/// Projector at `eye` looking at `target` of the wall, image up = world +y.
inline projection_planar::PoseInput pose_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double stamp_s) {
  projection_planar::PoseInput p;
  p.valid = true;
  p.stamp_s = stamp_s;
  p.outcome = Outcome::success();
  p.T_world_projector = render::look_at(eye, target, Eigen::Vector3d::UnitY());
  return p;
}

/// Eq. 1: pixel of world point X for a projector with pose T_world_projector.
inline Eigen::Vector2d eq1(const render::PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_projector,
                           const Eigen::Vector3d& x_world) {
  const Eigen::Vector3d x = k.K() * (T_world_projector.inverse() * x_world);
  return x.head<2>() / x.z();
}

/// Intensity-weighted centroid of channel `c` in a (2r+1)^2 window around `guess`.
inline Eigen::Vector2d centroid(const cv::Mat& bgr, int c, const Eigen::Vector2d& guess, int r,
                                double* mass = nullptr) {
  double m = 0.0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  const int u0 = static_cast<int>(std::lround(guess.x()));
  const int v0 = static_cast<int>(std::lround(guess.y()));
  for (int v = std::max(0, v0 - r); v <= std::min(bgr.rows - 1, v0 + r); ++v) {
    for (int u = std::max(0, u0 - r); u <= std::min(bgr.cols - 1, u0 + r); ++u) {
      const double w = bgr.at<cv::Vec3b>(v, u)[c];
      m += w;
      sum += w * Eigen::Vector2d(u, v);
    }
  }
  if (mass != nullptr) *mass = m;
  return m > 0.0 ? Eigen::Vector2d(sum / m) : Eigen::Vector2d(NAN, NAN);
}

}  // namespace mpar::projection_render::test
