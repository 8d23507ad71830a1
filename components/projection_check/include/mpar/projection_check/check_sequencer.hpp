// SPDX-License-Identifier: Apache-2.0
#pragma once

// When a check frame goes out and which camera frame shows it (issue 14, "Interleaving"). A check
// is two projector frames in place of content: a dark one, whose camera frame is the reference
// (the wall lit by ambient light only), then the marks, whose camera frame is measured against
// it. A camera frame shows a projector frame when it is stamped after the frame went out plus the
// display latency, after `settle_frames` such frames (a real projector and camera need a frame or
// two; the simulator's lock-step needs none). Between checks content passes through untouched.
// Middleware-free; times are nanoseconds of one clock (the node's, sim time in lock-step).

#include <cstdint>
#include <string>

#include <mpar/params/param_table.hpp>

namespace mpar::projection_check {

/// When checks run.
enum class CheckMode : std::uint8_t {
  interleaved,  ///< one check after every `period_frames` content frames
  dedicated,    ///< checks back to back, no content (a measurement run)
  on_request,   ///< only when requested (the node's trigger topic)
};

/// The schedule of checks. Each comment says what the setting trades.
struct CheckScheduleSettings {
  CheckMode mode = CheckMode::interleaved;
  /// Content frames between two checks (interleaved). Fewer: the calibration is watched more
  /// closely, but the content flickers more (a check takes two frames of it).
  int period_frames = 30;
  /// A camera frame stamped less than this after a check frame went out does not show it (the
  /// projector's and camera's pipeline delay). 0 for the simulator.
  double display_latency_s = 0.0;
  /// Camera frames after the first one that shows a check frame that are skipped (exposure that
  /// straddles the switch on hardware).
  int settle_frames = 0;
  /// A check frame whose camera frame has not come within this (node clock) is abandoned.
  double max_wait_s = 1.0;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of CheckScheduleSettings.
const params::Table<CheckScheduleSettings>& check_schedule_parameters();

/// What to send to the projector in place of a content frame.
enum class FrameChoice : std::uint8_t { content, dark, marks };

/// What a camera frame is to the check.
enum class CameraRole : std::uint8_t {
  none,       ///< not part of a check (or shows a check frame too early / while settling)
  reference,  ///< shows the dark frame: keep it
  marks,      ///< shows the marks: measure it against the reference
};

/// The state machine of one check at a time. Not thread-safe (the node calls it under its lock).
class CheckSequencer {
 public:
  /// Throws std::invalid_argument for settings that break a rule.
  explicit CheckSequencer(const CheckScheduleSettings& settings = CheckScheduleSettings{});

  /// A content frame is about to go out at `now_ns` (stamped `stamp_ns`): content, or the check
  /// frame to send instead. The frame goes out at max(now_ns, stamp_ns) for the display rule.
  FrameChoice on_content_frame(std::int64_t stamp_ns, std::int64_t now_ns);
  /// The marks asked for by the last FrameChoice::marks went out at `out_ns` (the node may have to
  /// wait for the frame's pose before it can draw them): only camera frames after this show them.
  void marks_sent(std::int64_t out_ns);
  /// The node could not draw the marks it was asked for (no pose for the frame, say): the check is
  /// dropped, the reason kept (last_abort()), and content goes out again.
  void abort(const std::string& reason);
  /// A camera frame stamped `stamp_ns` arrived: its role.
  CameraRole on_camera_frame(std::int64_t stamp_ns);
  /// Asks for a check at the next content frame (any mode).
  void request() { requested_ = true; }

  /// Checks whose marks frame was taken, and checks abandoned (abort or max_wait_s).
  std::uint64_t completed() const { return completed_; }
  std::uint64_t abandoned() const { return abandoned_; }
  const std::string& last_abort() const { return last_abort_; }
  bool idle() const { return phase_ == Phase::idle; }

 private:
  enum class Phase : std::uint8_t { idle, dark_shown, marks_due, marks_drawing, marks_shown };
  void drop(const std::string& reason);

  CheckScheduleSettings settings_;
  Phase phase_ = Phase::idle;
  int content_since_check_ = 0;
  bool requested_ = false;
  std::int64_t shown_ns_ = 0;   // when the current check frame went out
  int frames_after_shown_ = 0;  // camera frames that already showed it (settling)
  std::uint64_t completed_ = 0;
  std::uint64_t abandoned_ = 0;
  std::string last_abort_;
};

}  // namespace mpar::projection_check
