// SPDX-License-Identifier: Apache-2.0
// The simulated rig's time model (issue 15): camera exposure and transfer, the projector's refresh
// quantisation and display lag, and which projector frame is on the wall when. Middleware-free.
// All times are seconds on the sim clock.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace mpar::sim_rig {

/// When the camera integrates light and when its frame is available.
struct CameraTiming {
  double exposure_s = 0.0;        ///< exposure length; 0 = instantaneous (one render at the stamp)
  int exposure_samples = 1;       ///< sub-frames averaged over the exposure (motion blur); >= 1
  double transfer_delay_s = 0.0;  ///< end of exposure -> the frame is published
};

/// The n sample times of an exposure centred on `stamp_s`: midpoints of n equal sub-intervals of
/// [stamp - e/2, stamp + e/2]. Exposure 0 (or n 1) gives {stamp_s}. n < 1 counts as 1.
std::vector<double> exposure_sample_times_s(double stamp_s, const CameraTiming& camera);

/// When a projector frame reaches the wall.
struct ProjectorTiming {
  double refresh_hz = 60.0;    ///< frames are latched at k / refresh_hz; > 0
  double display_lag_s = 0.0;  ///< latch -> light on the wall; >= 0
};

/// One projector frame's time on the wall: [shown_from_s, shown_until_s).
struct ShownInterval {
  std::uint64_t key = 0;       ///< the caller's name of the frame
  double published_s = 0.0;    ///< when the projector received it
  double shown_from_s = 0.0;   ///< latch boundary + display lag
  double shown_until_s = 0.0;  ///< the next frame's shown_from_s
};

/// What submit() did with a frame.
struct SubmitResult {
  double latched_s = 0.0;     ///< the refresh boundary it is latched at
  double shown_from_s = 0.0;  ///< latched_s + display lag
  /// The frame it replaced before that one was ever shown (same refresh): counted as dropped.
  std::optional<std::uint64_t> replaced_key;
};

/// Which projector frame is on the wall when. A frame submitted at published_s is latched at the
/// first refresh boundary k / refresh_hz >= published_s (1e-9 s tolerance, so a frame published on
/// a boundary is latched there) and lit from that boundary + display_lag_s until the next frame's
/// shown_from. Two frames latched at the same boundary: the later replaces the earlier, which is
/// dropped (never shown, never reported). Bounded: frames that ended more than history_s before
/// the newest time it has seen (published or queried) are forgotten.
class ProjectorTimeline {
 public:
  /// Throws std::invalid_argument if refresh_hz <= 0, display_lag_s < 0 or history_s <= 0
  /// (or any is not finite).
  explicit ProjectorTimeline(const ProjectorTiming& timing = {}, double history_s = 1.0);

  /// Adds the frame `key` received at `published_s`. Throws std::invalid_argument naming both
  /// times if published_s is earlier than the last submitted frame's (or not finite).
  SubmitResult submit(std::uint64_t key, double published_s);

  /// The key of the frame on the wall at `t_s`; nullopt before the first frame is shown.
  /// Throws std::out_of_range for a time older than the kept history (see forgotten_before_s()).
  std::optional<std::uint64_t> shown_at(double t_s) const;

  /// The intervals not returned before that ended at or before `now_s` (their successor is on
  /// the wall), oldest first.
  std::vector<ShownInterval> take_finished(double now_s);

  /// Frames replaced before they were shown, since construction or clear().
  std::uint64_t dropped() const { return dropped_; }
  /// Finished intervals forgotten before take_finished() returned them.
  std::uint64_t unreported() const { return unreported_; }
  /// Queries before this time throw: the frames on the wall then are forgotten.
  double forgotten_before_s() const { return forgotten_before_s_; }
  /// True if the timeline still knows `key` (on the wall, waiting for its boundary, or kept history).
  bool holds(std::uint64_t key) const;
  /// The keys of the frame on the wall at `t_s` (if any) and of every later one, waiting ones
  /// included, in order: what a query at or after `t_s` can return.
  std::vector<std::uint64_t> keys_from(double t_s) const;
  /// The last submitted time (-infinity before the first).
  double last_published_s() const { return last_published_s_; }
  /// Frames kept (bounded by refresh_hz * history_s + the pending ones).
  std::size_t size() const { return frames_.size(); }
  const ProjectorTiming& timing() const { return timing_; }

  /// Forgets every frame (and the order rule); counters stay.
  void clear();

 private:
  struct Frame {
    std::uint64_t key;
    double published_s;
    double latched_s;
    double shown_from_s;
  };
  void forget_old(double newest_s);

  ProjectorTiming timing_;
  double history_s_;
  std::deque<Frame> frames_;  // ascending shown_from_s; frames_[i] ends at frames_[i + 1].shown_from_s
  std::size_t reported_ = 0;  // frames_[0, reported_) were returned by take_finished
  double last_published_s_;
  double forgotten_before_s_;
  std::uint64_t dropped_ = 0;
  std::uint64_t unreported_ = 0;
};

}  // namespace mpar::sim_rig
