// SPDX-License-Identifier: Apache-2.0
#pragma once
// Pairs each frame's tag detections with the camera_info of the same stamp. On a fresh start and
// in bags the detections of an image often arrive before its camera_info (the detector answers
// while the camera_info sample is still in flight); dropping those frames loses the first one. A
// frame is held, for a bounded time, until a camera_info that can serve it arrives. Middleware
// free: time is passed in (steady nanoseconds), the node drives expire() from a timer.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "mpar/planar_pose/camera_info.hpp"
#include "mpar/planar_pose/pose_estimator.hpp"

namespace mpar::planar_pose {

/// True when two calibrations give the same pixels: size, K, distortion model and coefficients.
bool same_calibration(const CameraInfo& a, const CameraInfo& b);

class CameraInfoMatcher {
 public:
  struct Frame {
    std::int64_t stamp_ns = 0;
    std::vector<TagObservation> observations;
  };
  /// A frame to answer now, with the calibration to use (nullopt: none known at its deadline).
  struct Ready {
    Frame frame;
    std::optional<CameraInfo> camera;
    /// Released by its deadline (or the max_held bound) without its own camera_info: `camera`
    /// is then the newest calibration known, if any.
    bool timed_out = false;
  };

  /// `wait_ns` >= 0: the longest a frame is held; `max_held` >= 1 frames at most (beyond, the
  /// oldest is released at once).
  CameraInfoMatcher(std::int64_t wait_ns, std::size_t max_held = 64);

  /// A valid camera_info stamped `stamp_ns`. Returns the held frames it releases, oldest first.
  std::vector<Ready> add_camera_info(std::int64_t stamp_ns, const CameraInfo& camera);
  /// A frame's detections, received at `now_ns`. Returns the frames to answer now (this one, and
  /// any held before it), oldest first; empty while it is held.
  std::vector<Ready> add_frame(Frame frame, std::int64_t now_ns);
  /// Releases the frames whose deadline is <= now_ns (and everything held before them).
  std::vector<Ready> expire(std::int64_t now_ns);

  std::size_t held() const { return held_.size(); }
  /// Seen a camera_info with the stamp of a frame: camera_info is published per image, so a
  /// frame without its own is held for it (otherwise the newest calibration serves every frame).
  bool per_frame() const { return per_frame_; }

 private:
  struct Held {
    Frame frame;
    std::int64_t deadline_ns = 0;
  };
  /// The calibration for a frame stamped `stamp_ns`, if it can be answered now.
  std::optional<CameraInfo> resolve(std::int64_t stamp_ns, bool deadline_passed);
  std::vector<Ready> release(std::int64_t now_ns, bool force_front);

  std::int64_t wait_ns_;
  std::size_t max_held_;
  std::map<std::int64_t, CameraInfo> history_;  ///< newest few camera_infos by stamp
  std::deque<Held> held_;
  bool per_frame_ = false;
};

}  // namespace mpar::planar_pose
