#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "mpar/projection_planar/fail_safe.hpp"
#include "mpar/projection_planar/warp.hpp"

namespace mpar::projection_planar {

struct GeneratedFrame {
  bool content_shown = false;
  std::string reason;  ///< why the fallback frame was produced
  WarpStats stats;
};

/// Warper + fail-safe: what a projection generator node calls per pose or per tick.
class PlanarProjectionGenerator {
 public:
  PlanarProjectionGenerator(Content content, planar_pose::CameraInfo projector, WarpSettings warp,
                            FailSafeSettings fail_safe);

  /// Writes the projector frame for `pose` at time `now_s` into `frame`.
  GeneratedFrame generate(const PoseInput& pose, double now_s, cv::Mat& frame);

  const PlanarWarper& warper() const { return warper_; }
  const FailSafePolicy& policy() const { return policy_; }

 private:
  PlanarWarper warper_;
  FailSafePolicy policy_;
};

}  // namespace mpar::projection_planar
