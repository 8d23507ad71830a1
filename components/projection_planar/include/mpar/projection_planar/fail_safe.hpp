// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::projection_planar {

/// When the generator may show content. Wrong content on a site is worse than none
/// (docs/architecture.md). Every field may change while a node runs (fail_safe_parameters()).
struct FailSafeSettings {
  double max_pose_age_s = 0.15;      ///< older poses are stale
  double max_future_s = 0.05;        ///< poses stamped further ahead of "now" are rejected (clock error)
  bool allow_degraded = true;        ///< show content while tracking is degraded
  double min_content_depth_m = 0.2;  ///< content nearer to the projector than this: reject
  double max_content_depth_m = 6.0;  ///< content farther than this: reject
  std::string fallback = "dark";     ///< dark | marker (red "TRACKING LOST" frame)

  /// Every violated rule (table and cross-field), each prefixed by `prefix`.
  std::vector<std::string> violations(const std::string& prefix = "") const;
  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projection_planar fail-safe settings") const;
};

/// The parameter table of FailSafeSettings (all live): the generator nodes' fail-safe
/// parameters, validate() and the README tables come from it.
const params::Table<FailSafeSettings>& fail_safe_parameters();

/// The newest pose the generator holds.
struct PoseInput {
  bool valid = false;  ///< false until a first pose has arrived
  double stamp_s = 0.0;
  /// The tracker's verdict on this pose: ok, degraded (usable, detail = its warning) or why it
  /// is not to be used.
  Outcome outcome = Outcome::failure(Code::not_initialised, "no pose");
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();
};

/// Whether a frame may show content. `outcome`: ok; degraded = shown on a degraded pose
/// (allow_degraded, detail "tracking degraded: ..."); otherwise withheld because of
/// not_initialised (no pose received), invalid_input (non-finite stamp, projector pose not a
/// rigid transform), stale (older than max_pose_age_s or stamped more than max_future_s ahead),
/// the tracker's own code (its pose is not usable: detail "tracking lost: ..."), quality_gate
/// (degraded pose while allow_degraded is off; content depth outside the limits).
struct FailSafeDecision {
  Outcome outcome = Outcome::failure(Code::not_initialised, "not decided");
  /// Content may be shown (ok or degraded).
  bool show_content() const { return outcome.usable(); }
};

class FailSafePolicy {
 public:
  explicit FailSafePolicy(FailSafeSettings settings);

  /// `content_min/max_depth_m`: item corner depths in the projector frame for this pose.
  FailSafeDecision decide(const PoseInput& pose, double now_s, double content_min_depth_m,
                          double content_max_depth_m) const;
  /// Black, or black with a red border and "TRACKING LOST" plus the reason.
  void render_fallback(cv::Mat& frame, cv::Size size, const std::string& reason) const;

  const FailSafeSettings& settings() const { return settings_; }

 private:
  FailSafeSettings settings_;
  bool marker_ = false;
};

}  // namespace mpar::projection_planar
