// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_evaluator/evaluation.hpp"

#include <cmath>

namespace mpar::projection_evaluator {

std::optional<Eigen::Vector2d> drawn_pixel(const render::PinholeIntrinsics& K,
                                           const Eigen::Isometry3d& T_world_projector, const Eigen::Vector3d& X_world) {
  return render::project(K, T_world_projector.inverse() * X_world);
}

std::vector<PointError> evaluate_points(const sim_rig::RayCaster& scene, const render::PinholeIntrinsics& K_given,
                                        const Eigen::Isometry3d& T_world_projector_estimated,
                                        const render::PinholeIntrinsics& K_true,
                                        const Eigen::Isometry3d& T_world_projector_true,
                                        const std::vector<Eigen::Vector3d>& planned_world_m) {
  std::vector<PointError> out;
  for (const auto& X : planned_world_m) {
    PointError e;
    e.planned_world_m = X;
    const Eigen::Vector3d origin = T_world_projector_true.translation();
    const double range = (X - origin).norm();
    // Occluded if the scene is hit more than 5 mm before the point (the point itself is on a surface).
    e.visible = !scene.cast(origin, (X - origin) / range, 1e-6, range - 0.005).has_value();
    const auto uv = drawn_pixel(K_given, T_world_projector_estimated, X);
    if (uv) {
      e.projector_px = *uv;
      e.in_frame =
          uv->x() >= -0.5 && uv->y() >= -0.5 && uv->x() <= K_given.width - 0.5 && uv->y() <= K_given.height - 0.5;
      e.landed_world_m = sim_rig::projector_pixel_to_world(scene, K_true, T_world_projector_true, *uv);
      if (e.landed_world_m) e.error_m = (*e.landed_world_m - X).norm();
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace mpar::projection_evaluator
