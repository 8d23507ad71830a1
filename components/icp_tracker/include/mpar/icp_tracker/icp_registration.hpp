// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <mpar/icp_tracker/icp_settings.hpp>
#include <mpar/outcome/outcome.hpp>
#include <string>
#include <vector>

namespace mpar::icp {

/// Wall-clock cost of one registration, milliseconds.
struct IcpTimings {
  double prepare_ms = 0.0;  ///< NaN filtering, voxel grid, subset
  double solve_ms = 0.0;    ///< correspondences + updates
  double total_ms = 0.0;
};

/// Outcome of one registration. `T_world_depth` is the last estimate even when !outcome.ok()
/// (for diagnostics); use it only when ok.
struct IcpResult {
  /// ok, or why not: invalid_input (empty cloud, non-finite guess, invalid settings),
  /// not_initialised (no target), insufficient_data (too few valid points, no correspondences),
  /// diverged (step from the guess beyond the bounds), degenerate (eigenvalue ratio),
  /// quality_gate (inlier ratio, rmse), internal_error. When several gates fail the code is the
  /// first of insufficient_data, diverged, degenerate, quality_gate and the detail lists them all.
  Outcome outcome = Outcome::failure(Code::not_initialised, "no registration run");
  Eigen::Isometry3d T_world_depth = Eigen::Isometry3d::Identity();
  double rmse_m = 0.0;         ///< point-to-plane (gicp: point-to-point) RMS over inliers
  double inlier_ratio = 0.0;   ///< inliers / source_points_used
  int iterations = 0;          ///< Gauss–Newton updates over all stages
  int source_points_used = 0;  ///< points of the last stage
  /// Every stage with more than one allowed iteration ended by the convergence thresholds
  /// (single-iteration stages are refinements).
  bool converged = false;
  bool degenerate = false;
  /// Smallest / largest eigenvalue of the scaled normal equations at the solution (see
  /// RegistrationSettings::min_eigenvalue_ratio); 0 if not computed.
  double eigenvalue_ratio = 0.0;
  /// Eigenvector of the smallest eigenvalue: (rotation about world axes through the source
  /// centroid, scaled by the cloud radius; translation) — the least constrained motion.
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
  /// rmse² H⁻¹ of the update (ω [rad] about world axes through the source centroid, t [m]);
  /// zero when degenerate or not computed (gicp, baseline).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double step_translation_m = 0.0;  ///< |t(result) - t(guess)|
  double step_rotation_deg = 0.0;   ///< angle of R(guess)ᵀ R(result)
  IcpTimings timings;
};

class NeighbourIndex;
class GicpBackend;

/// Registers depth-camera clouds against one fixed model cloud in `world`.
/// The target KD-tree is built once in set_target. Not thread-safe.
class IcpRegistration {
 public:
  /// Throws std::invalid_argument listing every settings violation.
  explicit IcpRegistration(const RegistrationSettings& settings);
  ~IcpRegistration();
  IcpRegistration(IcpRegistration&&) noexcept;
  IcpRegistration& operator=(IcpRegistration&&) noexcept;

  /// Model points and unit normals in `world`, thinned by settings().target_voxel_leaf_m, KD-tree
  /// built here. Throws std::invalid_argument if empty, sizes differ, a value is not finite or a
  /// normal is not unit length (±1e-3).
  void set_target(const std::vector<Eigen::Vector3f>& points_world, const std::vector<Eigen::Vector3f>& normals_world);
  bool has_target() const;
  std::size_t target_size() const;

  /// Aligns `points_depth` (depth optical frame; NaN points are skipped) starting from
  /// `T_world_depth_guess`. Per-frame problems (no target, empty cloud, NaN guess, too few
  /// points, quality gates, divergence, degeneracy) come back as an outcome that is not ok (see
  /// IcpResult::outcome); never throws.
  IcpResult align(const std::vector<Eigen::Vector3f>& points_depth, const Eigen::Isometry3d& T_world_depth_guess) const;
  /// As above with other settings against the same target (e.g. initialisation vs tracking);
  /// invalid settings give invalid_input with the violations as detail.
  IcpResult align(const std::vector<Eigen::Vector3f>& points_depth, const Eigen::Isometry3d& T_world_depth_guess,
                  const RegistrationSettings& settings) const;

  const RegistrationSettings& settings() const { return settings_; }

 private:
  const NeighbourIndex& neighbour_index(NeighbourSearch which) const;
  GicpBackend& gicp_backend() const;

  RegistrationSettings settings_;
  std::vector<Eigen::Vector3f> target_points_;
  std::vector<Eigen::Vector3f> target_normals_;
  // Built in set_target for the configured method, lazily for others (mutable: align is logically const).
  mutable std::unique_ptr<NeighbourIndex> index_;
  mutable std::unique_ptr<NeighbourIndex> pcl_index_;
  mutable std::unique_ptr<GicpBackend> gicp_;
};

/// Source preparation shared by the methods: takes every k-th point so that at most
/// `max_input_points` remain (0 = all), drops non-finite points and points within `min_range_m` of
/// the sensor, averages per `voxel_leaf_m` voxel (0 = none), then shuffles with `seed` and keeps
/// at most `max_points` (0 = all). Any prefix of the result is a uniform random subset.
std::vector<Eigen::Vector3f> prepare_source(const std::vector<Eigen::Vector3f>& points, double voxel_leaf_m,
                                            int max_points, double min_range_m, std::uint32_t seed,
                                            int max_input_points = 0);

/// Indices (ascending) of the target points kept by a `voxel_leaf_m` grid: per occupied voxel the
/// point closest to the voxel's centroid (0 = keep all).
std::vector<std::uint32_t> thin_target(const std::vector<Eigen::Vector3f>& points, double voxel_leaf_m);

/// "From-scratch full-cloud ICP as the paper did it", for benchmark comparison only:
/// pcl::IterativeClosestPoint (point-to-point) on every finite point, the target KD-tree rebuilt
/// on each call, from the given guess. Never throws for per-call problems (returns an outcome
/// that is not ok).
IcpResult full_cloud_icp_baseline(const std::vector<Eigen::Vector3f>& points_depth,
                                  const std::vector<Eigen::Vector3f>& target_points_world,
                                  const Eigen::Isometry3d& T_world_depth_guess, int max_iterations = 50,
                                  double max_correspondence_distance_m = 0.05);

/// Rotation angle between two poses (degrees) and translation distance (metres).
double rotation_angle_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translation_distance_m(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace mpar::icp
