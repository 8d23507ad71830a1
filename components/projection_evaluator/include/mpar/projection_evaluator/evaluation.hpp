// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where planned points truly land: the per-frame error of an estimated projector pose.

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>

namespace mpar::projection_evaluator {

/// Where one planned world point truly lands when the pipeline projects it with its estimated
/// projector pose and the given intrinsics, while the real projector has the true pose and
/// intrinsics (simulator ground truth).
struct PointError {
  Eigen::Vector3d planned_world_m = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> landed_world_m;  ///< nullopt: the ray leaves the scene
  Eigen::Vector2d projector_px = Eigen::Vector2d::Zero();
  bool in_frame = false;  ///< the pixel is inside the projector image
  /// The true projector sees the planned point (nothing of the scene stands in between): a
  /// point it cannot reach is no measure of the projection's accuracy.
  bool visible = true;
  double error_m = 0.0;  ///< |landed - planned|, valid when landed and in frame
};

/// Pixel the pipeline draws `X_world` at: the given projector model applied to its estimate.
std::optional<Eigen::Vector2d> drawn_pixel(const render::PinholeIntrinsics& K_given,
                                           const Eigen::Isometry3d& T_world_projector_estimated,
                                           const Eigen::Vector3d& X_world);

/// One PointError per planned point, in order: the pipeline draws each at drawn_pixel(K_given,
/// estimate); the true projector (K_true, T_world_projector_true) casts that pixel onto `scene`
/// (exact ray casting), and the error is the distance of the hit from the planned point.
std::vector<PointError> evaluate_points(const sim_rig::RayCaster& scene, const render::PinholeIntrinsics& K_given,
                                        const Eigen::Isometry3d& T_world_projector_estimated,
                                        const render::PinholeIntrinsics& K_true,
                                        const Eigen::Isometry3d& T_world_projector_true,
                                        const std::vector<Eigen::Vector3d>& planned_world_m);

}  // namespace mpar::projection_evaluator
