// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <mpar/params/param_table.hpp>

namespace mpar::icp {

/// point_to_plane: our own Gauss–Newton on point-to-plane residuals (Huber kernel) with a
/// nanoflann KD-tree over the target; gicp: pcl::GeneralizedIterativeClosestPoint on the same
/// downsampled source and a target whose KD-tree and covariances are built once.
enum class IcpMethod { point_to_plane, gicp };

/// Which KD-tree answers the point-to-plane nearest-neighbour queries (PCL's FLANN tree is kept
/// for comparison; nanoflann answers the same queries several times faster).
enum class NeighbourSearch { nanoflann, pcl_kdtree_flann };

/// One coarse-to-fine stage: the first `source_points` of the (shuffled) prepared source, NN
/// correspondences within `max_correspondence_distance_m`, up to `max_iterations` Gauss–Newton
/// updates (each with fresh correspondences). A last stage with many points and one iteration is
/// a cheap refinement: one neighbour pass gives the accuracy of many points.
struct IcpStage {
  double max_correspondence_distance_m = 0.04;
  int source_points = 1000;  ///< 0 = all prepared points
  int max_iterations = 10;
};

/// One registration: source preparation, stages, convergence and quality gates.
struct RegistrationSettings {
  IcpMethod method = IcpMethod::point_to_plane;
  NeighbourSearch neighbour_search = NeighbourSearch::nanoflann;
  /// Input thinned by a regular stride to at most this many points before the grid (bounds the
  /// per-frame cost of a 640×576 cloud); 0 = no thinning.
  int max_input_points = 60000;
  double voxel_leaf_m = 0.02;  ///< source voxel grid (centroid per voxel); 0 = no grid
  /// Model thinning in set_target (one sample per voxel): point-to-plane needs ~1 sample per cm²
  /// on planes, and a denser model only makes every KD-tree query slower. 0 = use all points.
  /// Only the settings an IcpRegistration is constructed with apply (the target is built once).
  double target_voxel_leaf_m = 0.01;
  int min_source_points = 200;  ///< fewer valid points → failure "too few valid points"
  double min_range_m = 0.1;     ///< depth points closer than this to the sensor are skipped
  /// Coarse to fine; correspondence distances non-increasing. The last stage defines the quality
  /// (inliers within its distance, rmse, degeneracy). gicp: one PCL run per stage.
  std::vector<IcpStage> stages{{0.04, 1000, 10}, {0.04, 6000, 1}};
  double huber_delta_m = 0.005;             ///< robust kernel on the point-to-plane residual
  double convergence_translation_m = 1e-4;  ///< a stage stops when an update moves less than this...
  double convergence_rotation_deg = 0.01;   ///< ...and turns less than this
  double min_inlier_ratio = 0.5;            ///< inliers / points of the last stage
  double max_rmse_m = 0.015;                ///< point-to-plane RMS over inliers
  /// Smallest / largest eigenvalue of the scaled 6×6 normal equations; below = degenerate
  /// (e.g. one wall leaves 3 DOF unconstrained).
  double min_eigenvalue_ratio = 1e-3;
  double max_step_translation_m = 0.10;  ///< result farther than this from the guess = divergence
  double max_step_rotation_deg = 10.0;   ///< result turned more than this from the guess = divergence
  std::uint32_t seed = 1;                ///< subset order (deterministic)

  /// Largest stage point count (0 if a stage takes all points).
  int max_stage_points() const;
  /// Every violated rule as "<prefix><name> = <value>: <rule>": the rules of
  /// registration_parameters() plus the cross-field ones (at least one stage, the three stage
  /// lists of equal length, distances non-increasing, stage points 0 or >= min_source_points).
  std::vector<std::string> violations(const std::string& prefix) const;
};

/// The parameter table of RegistrationSettings (names, rules, docs, which may change while
/// tracking); IcpSettings uses it twice, under `initialisation.` and `tracking.`. The stages are
/// three lists of equal length, one entry per stage: `stages.max_correspondence_distance_m`,
/// `stages.source_points`, `stages.max_iterations`.
const params::Table<RegistrationSettings>& registration_parameters();

/// The tracker: one registration set for tag (re)initialisation, one for warm-started tracking.
struct IcpSettings {
  /// From a tag pose: coarse to fine, more iterations, wider divergence bounds.
  RegistrationSettings initialisation = [] {
    RegistrationSettings s;
    s.stages = {{0.15, 1000, 15}, {0.06, 2000, 10}, {0.04, 8000, 2}};
    s.max_step_translation_m = 0.25;
    s.max_step_rotation_deg = 20.0;
    return s;
  }();
  /// From the previous (predicted) pose.
  RegistrationSettings tracking;
  bool constant_velocity_prediction = true;  ///< extrapolate the last motion to the new stamp
  /// Prediction is skipped (previous pose used) when frames are farther apart than this.
  double max_prediction_gap_s = 0.5;
  /// true: when tracking fails in a frame that also carries a tag pose, re-initialise from it in
  /// the same frame; false: become lost and re-initialise on the next frame with a tag pose.
  bool reinitialise_in_same_frame = false;

  /// Every violated rule of icp_parameters() and the cross-field rules (each set's, and one
  /// target_voxel_leaf_m for both sets), each as "<prefix><name> = <value>: <rule>".
  std::vector<std::string> violations(const std::string& prefix = "") const;
  /// Throws one std::invalid_argument listing every violation (prefixed with `source`, e.g. a file).
  void validate(const std::string& source = "IcpSettings") const;
};

/// The parameter table of IcpSettings: registration_parameters() under `initialisation.` and
/// `tracking.` but for target_voxel_leaf_m, which is one top-level `target_voxel_leaf_m` (one
/// model cloud serves both sets: it sets both), and the tracker's own settings. The node's parameters, validate() and
/// the README table come from it; the fields marked live() can change while tracking
/// (IcpTracker::update_live_settings).
const params::Table<IcpSettings>& icp_parameters();

}  // namespace mpar::icp
