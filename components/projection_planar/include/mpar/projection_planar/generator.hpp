// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "mpar/projection_planar/fail_safe.hpp"
#include "mpar/projection_planar/warp.hpp"

namespace mpar::projection_planar {

/// One projector frame. `outcome`: the fail-safe's decision (FailSafeDecision), or quality_gate
/// "content item behind the projector" when an item would be drawn through the projector plane.
struct GeneratedFrame {
  Outcome outcome = Outcome::failure(Code::not_initialised, "not generated");
  WarpStats stats;
  /// The frame shows the content (ok or degraded); otherwise it is the fallback frame.
  bool content_shown() const { return outcome.usable(); }
};

/// Warper + fail-safe: what a projection generator node calls per pose or per tick.
class PlanarProjectionGenerator {
 public:
  PlanarProjectionGenerator(Content content, planar_pose::CameraInfo projector, WarpSettings warp,
                            FailSafeSettings fail_safe);

  /// Writes the projector frame for `pose` at time `now_s` into `frame`.
  GeneratedFrame generate(const PoseInput& pose, double now_s, cv::Mat& frame);

  /// New fail-safe settings from the next frame on (all of them may change while running).
  /// Throws std::invalid_argument if they are invalid, and keeps the old ones.
  void update_fail_safe(const FailSafeSettings& settings);

  const PlanarWarper& warper() const { return warper_; }
  const FailSafePolicy& policy() const { return policy_; }

 private:
  PlanarWarper warper_;
  FailSafePolicy policy_;
};

}  // namespace mpar::projection_planar
