#pragma once

#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "mpar/planar_pose/pose_estimator.hpp"

namespace mpar::projection_planar {

/// When the generator may show content. Wrong content on a site is worse than none (docs/architecture.md).
struct FailSafeSettings {
  double max_pose_age_s = 0.15;      ///< older poses are stale
  double max_future_s = 0.05;        ///< poses stamped further ahead of "now" are rejected (clock error)
  bool allow_degraded = true;        ///< show content while tracking is degraded
  double min_content_depth_m = 0.2;  ///< content nearer to the projector than this: reject
  double max_content_depth_m = 6.0;  ///< content farther than this: reject
  std::string fallback = "dark";     ///< dark | marker (red "TRACKING LOST" frame)

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projection_planar fail-safe settings") const;
};

/// The newest pose the generator holds.
struct PoseInput {
  bool valid = false;  ///< false until a first pose has arrived
  double stamp_s = 0.0;
  planar_pose::TrackingStatus status = planar_pose::TrackingStatus::lost;
  std::string reason;
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();
};

struct FailSafeDecision {
  bool show_content = false;
  std::string reason;  ///< why content is withheld (empty when shown)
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
