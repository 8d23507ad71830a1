#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>

namespace mpar::projection_evaluator {

/// Where one planned world point truly lands when the pipeline projects it with its estimated
/// projector pose and the given intrinsics, while the real projector has the true pose and
/// intrinsics (simulator ground truth).
struct PointError {
  Eigen::Vector3d planned_world = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> landed_world;  ///< nullopt: the ray leaves the scene
  Eigen::Vector2d projector_px = Eigen::Vector2d::Zero();
  bool in_frame = false;  ///< the pixel is inside the projector image
  /// The true projector sees the planned point (nothing of the scene stands in between): a
  /// point it cannot reach is no measure of the projection's accuracy.
  bool visible = true;
  double error_m = 0.0;   ///< |landed - planned|, valid when landed and in frame
};

/// Pixel the pipeline draws `X_world` at: the given projector model applied to its estimate.
std::optional<Eigen::Vector2d> drawn_pixel(const render::PinholeIntrinsics& K_given,
                                           const Eigen::Isometry3d& T_world_projector_estimated,
                                           const Eigen::Vector3d& X_world);

std::vector<PointError> evaluate_points(const sim_rig::RayCaster& scene, const render::PinholeIntrinsics& K_given,
                                        const Eigen::Isometry3d& T_world_projector_estimated,
                                        const render::PinholeIntrinsics& K_true,
                                        const Eigen::Isometry3d& T_world_projector_true,
                                        const std::vector<Eigen::Vector3d>& planned_world);

/// Accumulates errors per method and per bucket (e.g. distance, angle) and prints tables.
class ErrorTable {
 public:
  /// Adds one error to a bucket. Call add(method, "all", "all", e) once per point for the
  /// totals, and once per other grouping (distance, angle).
  void add(const std::string& method, const std::string& bucket_kind, const std::string& bucket, double error_m);
  /// "method kind bucket n median_mm p95_mm max_mm" rows; the bucket "all" is the total.
  std::string format() const;
  std::string csv() const;
  /// Median and p95 in metres of `method` over everything; nullopt if nothing was added.
  std::optional<std::pair<double, double>> summary(const std::string& method) const;

 private:
  std::map<std::string, std::map<std::string, std::map<std::string, std::vector<double>>>> errors_;
};

double percentile(std::vector<double> v, double p);

}  // namespace mpar::projection_evaluator
