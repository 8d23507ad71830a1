// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_evaluator/frame_matcher.hpp"

#include <utility>

namespace mpar::projection_evaluator {

FrameMatcher::FrameMatcher(TruthFrames frames, std::size_t max_buffered)
    : frames_(std::move(frames)), max_buffered_(max_buffered) {}

void FrameMatcher::add_projector_intrinsics(std::int64_t stamp_ns, const render::PinholeIntrinsics& K_projector_true) {
  truth_[stamp_ns].K_projector_true = K_projector_true;
}

void FrameMatcher::add_transform(std::int64_t stamp_ns, const std::string& parent_frame, const std::string& child_frame,
                                 const Eigen::Isometry3d& T_parent_child) {
  if (parent_frame != frames_.world_frame) return;
  if (child_frame == frames_.projector_frame) truth_[stamp_ns].T_world_projector_true = T_parent_child;
  if (child_frame == frames_.camera_frame) truth_[stamp_ns].T_world_camera_true = T_parent_child;
}

void FrameMatcher::add_tracking(TrackingSample sample) { pending_.push_back(std::move(sample)); }

std::vector<MatchedFrame> FrameMatcher::take_ready() {
  std::vector<MatchedFrame> ready;
  for (auto it = pending_.begin(); it != pending_.end();) {
    const auto t = truth_.find(it->stamp_ns);
    if (t == truth_.end() || !t->second.complete()) {
      ++it;
      continue;
    }
    ready.push_back({std::move(*it), t->second});
    it = pending_.erase(it);
  }
  prune();
  return ready;
}

void FrameMatcher::prune() {
  // Truth older than the window is not needed any more; a result whose truth never came is
  // dropped once the window has moved past it.
  while (truth_.size() > max_buffered_) truth_.erase(truth_.begin());
  while (pending_.size() > max_buffered_) pending_.erase(pending_.begin());
}

}  // namespace mpar::projection_evaluator
