// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_planar/generator.hpp"

namespace mpar::projection_planar {

PlanarProjectionGenerator::PlanarProjectionGenerator(Content content, planar_pose::CameraInfo projector,
                                                     WarpSettings warp, FailSafeSettings fail_safe)
    : warper_(std::move(content), std::move(projector), warp), policy_(std::move(fail_safe)) {}

GeneratedFrame PlanarProjectionGenerator::generate(const PoseInput& pose, double now_s, cv::Mat& frame) {
  GeneratedFrame out;
  const cv::Size size(warper_.projector().width_px, warper_.projector().height_px);
  WarpStats depth;
  if (pose.valid && pose.T_world_projector.matrix().allFinite()) depth = warper_.depth_range(pose.T_world_projector);
  const FailSafeDecision decision = policy_.decide(pose, now_s, depth.min_depth_m, depth.max_depth_m);
  out.outcome = decision.outcome;
  if (!decision.show_content()) {
    policy_.render_fallback(frame, size, out.outcome.detail);
    out.stats = depth;
    return out;
  }
  out.stats = warper_.render(pose.T_world_projector, frame);
  if (out.stats.items_behind > 0) {
    // Half an item would be drawn wrapped through infinity: withhold the whole frame.
    out.outcome = Outcome::failure(Code::quality_gate, "content item behind the projector");
    policy_.render_fallback(frame, size, out.outcome.detail);
  }
  return out;
}

void PlanarProjectionGenerator::update_fail_safe(const FailSafeSettings& settings) {
  policy_ = FailSafePolicy(settings);  // validates before anything changes
}

}  // namespace mpar::projection_planar
