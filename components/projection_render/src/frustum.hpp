// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <optional>
#include <utility>

#include <Eigen/Core>

#include "mpar/renderer/camera_model.hpp"

namespace mpar::projection_render::detail {

/// The projector's view volume in its optical frame as half-spaces n·p + c >= 0: the near and far
/// planes and the four image borders widened by `margin_px`.
class Frustum {
 public:
  Frustum(const render::PinholeIntrinsics& intrinsics, double margin_px);

  bool contains(const Eigen::Vector3d& p_projector) const;
  /// The part of segment a-b inside the volume as parameters [t0, t1] of a + t (b - a), or nullopt.
  std::optional<std::pair<double, double>> clip(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

 private:
  std::array<Eigen::Vector4d, 6> planes_;  // (n, c)
};

/// Eq. 1 for a point of the projector frame with z > 0: pixel (OpenCV convention).
inline Eigen::Vector2d project_pixel(const render::PinholeIntrinsics& k, const Eigen::Vector3d& p) {
  return {k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

}  // namespace mpar::projection_render::detail
