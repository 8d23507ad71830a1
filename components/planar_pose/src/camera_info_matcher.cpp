// SPDX-License-Identifier: Apache-2.0
#include "mpar/planar_pose/camera_info_matcher.hpp"

#include <iterator>
#include <limits>
#include <stdexcept>

namespace mpar::planar_pose {
namespace {

constexpr std::size_t kHistory = 32;  // camera_infos kept: a second of frames at 30 fps

}  // namespace

bool same_calibration(const CameraInfo& a, const CameraInfo& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px && a.K == b.K &&
         a.distortion_model == b.distortion_model && a.D == b.D;
}

CameraInfoMatcher::CameraInfoMatcher(std::int64_t wait_ns, std::size_t max_held)
    : wait_ns_(wait_ns), max_held_(max_held) {
  if (wait_ns < 0) throw std::invalid_argument("CameraInfoMatcher: wait must be >= 0");
  if (max_held < 1) throw std::invalid_argument("CameraInfoMatcher: max_held must be >= 1");
}

std::optional<CameraInfo> CameraInfoMatcher::resolve(std::int64_t stamp_ns, bool deadline_passed) {
  const auto exact = history_.find(stamp_ns);
  if (exact != history_.end()) {
    per_frame_ = true;
    return exact->second;
  }
  if (history_.empty()) return std::nullopt;
  const std::int64_t newest = history_.rbegin()->first;
  // Per-frame camera_info: this frame's own may still come, unless a newer one already did
  // (camera_info is published in stamp order, so it was lost).
  if (per_frame_ && newest < stamp_ns && !deadline_passed) return std::nullopt;
  // The newest calibration not after the frame, else the oldest known.
  auto it = history_.upper_bound(stamp_ns);
  if (it == history_.begin()) return it->second;
  return std::prev(it)->second;
}

std::vector<CameraInfoMatcher::Ready> CameraInfoMatcher::release(std::int64_t now_ns, bool force_front) {
  std::vector<Ready> out;
  while (!held_.empty()) {
    Held& h = held_.front();
    std::optional<CameraInfo> camera = resolve(h.frame.stamp_ns, false);
    bool timed_out = false;
    if (!camera) {
      if (now_ns < h.deadline_ns && !(force_front && out.empty())) break;  // later frames wait behind it
      camera = resolve(h.frame.stamp_ns, true);
      timed_out = true;
    }
    out.push_back(Ready{std::move(h.frame), std::move(camera), timed_out});
    held_.pop_front();
  }
  return out;
}

std::vector<CameraInfoMatcher::Ready> CameraInfoMatcher::add_camera_info(std::int64_t stamp_ns,
                                                                         const CameraInfo& camera) {
  history_[stamp_ns] = camera;
  while (history_.size() > kHistory) history_.erase(history_.begin());
  // Deadlines are not checked here (no clock): a frame with nothing to use stays held.
  return release(std::numeric_limits<std::int64_t>::min(), false);
}

std::vector<CameraInfoMatcher::Ready> CameraInfoMatcher::add_frame(Frame frame, std::int64_t now_ns) {
  held_.push_back(Held{std::move(frame), now_ns + wait_ns_});
  std::vector<Ready> out = release(now_ns, false);
  // Bounded: the oldest held frame is answered with what there is.
  while (held_.size() > max_held_) {
    auto more = release(now_ns, true);
    out.insert(out.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  }
  return out;
}

std::vector<CameraInfoMatcher::Ready> CameraInfoMatcher::expire(std::int64_t now_ns) { return release(now_ns, false); }

}  // namespace mpar::planar_pose
