// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>
#include <mpar/icp_tracker/icp_registration.hpp>
#include <mpar/icp_tracker/icp_settings.hpp>
#include <optional>
#include <string>
#include <vector>

namespace mpar::icp {

enum class TrackState { uninitialised, tracking, lost };
const char* to_string(TrackState state);

/// What one update did.
enum class TrackAction {
  none,         ///< nothing registered (no tag pose while uninitialised/lost)
  initialised,  ///< registered from the tag pose (first time or after loss)
  tracked,      ///< registered from the previous / predicted pose
};

struct TrackResult {
  TrackState state = TrackState::uninitialised;  ///< after this update
  TrackAction action = TrackAction::none;
  /// ok: T_world_depth is this frame's registered pose. Else why not: invalid_input (stamp or
  /// tag pose not finite), not_initialised (uninitialised or lost and no tag pose), or the code
  /// of the failed registration (IcpResult::outcome), with the detail saying which phase failed.
  Outcome outcome = Outcome::failure(Code::not_initialised, "no update");
  Eigen::Isometry3d T_world_depth = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_depth_guess = Eigen::Isometry3d::Identity();  ///< where ICP started
  IcpResult icp;  ///< the last registration run in this update (tracking or initialisation)
  double time_ms = 0.0;
};

/// Hybrid tracking (paper §3.1.4): a tag pose initialises ICP, then each depth frame is
/// registered from the previous pose (optionally extrapolated with constant velocity). A failed
/// registration (quality gates, step too far from the prediction, degeneracy) makes the tracker
/// lost; the next frame with a tag pose re-initialises it. Not thread-safe.
class IcpTracker {
 public:
  /// Throws std::invalid_argument listing every settings violation.
  explicit IcpTracker(const IcpSettings& settings);

  /// Model cloud in `world` (see IcpRegistration::set_target); resets the tracker to uninitialised.
  void set_target(const std::vector<Eigen::Vector3f>& points_world, const std::vector<Eigen::Vector3f>& normals_world);

  /// One depth frame at `stamp_s` (depth optical frame points, NaN allowed) and, if available,
  /// the tag-based depth pose of the same instant (see frames.hpp). Never throws.
  TrackResult update(double stamp_s, const std::vector<Eigen::Vector3f>& points_depth,
                     const std::optional<Eigen::Isometry3d>& T_world_depth_from_tags);

  /// Back to uninitialised (e.g. after a relocalisation request).
  void reset();

  TrackState state() const { return state_; }
  /// Last valid pose, if any since the last (re)initialisation.
  std::optional<Eigen::Isometry3d> last_pose() const;
  const IcpSettings& settings() const { return settings_; }
  /// Applies the settings marked live() in icp_parameters() from the next update on (quality
  /// gates, stages, source preparation, prediction). Throws std::invalid_argument if `settings`
  /// is invalid or differs in a setting that needs a new target (method, neighbour_search,
  /// target_voxel_leaf_m), and leaves the tracker unchanged.
  void update_live_settings(const IcpSettings& settings);

 private:
  TrackResult initialise(double stamp_s, const std::vector<Eigen::Vector3f>& points_depth,
                         const Eigen::Isometry3d& T_world_depth_tag);
  Eigen::Isometry3d predict(double stamp_s) const;
  void accept(double stamp_s, const Eigen::Isometry3d& T_world_depth);

  IcpSettings settings_;
  IcpRegistration registration_;  // one target KD-tree for both phases
  TrackState state_ = TrackState::uninitialised;
  bool has_pose_ = false;
  bool has_previous_ = false;  // a pose before the last one, for the velocity
  double stamp_s_ = 0.0, previous_stamp_s_ = 0.0;
  Eigen::Isometry3d T_world_depth_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d previous_T_world_depth_ = Eigen::Isometry3d::Identity();
};

}  // namespace mpar::icp
