// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/check_sequencer.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace mpar::projection_check {

const params::Table<CheckScheduleSettings>& check_schedule_parameters() {
  using S = CheckScheduleSettings;
  static const params::Table<S> table{
      params::choice("mode", &S::mode,
                     {{"interleaved", CheckMode::interleaved},
                      {"dedicated", CheckMode::dedicated},
                      {"on_request", CheckMode::on_request}},
                     "interleaved: a check every period_frames; dedicated: back to back; on_request: on the trigger"),
      params::field("period_frames", &S::period_frames, "", "content frames between two checks (interleaved)")
          .at_least(1),
      params::field("display_latency_s", &S::display_latency_s, "s",
                    "camera frames stamped less than this after a check frame went out do not show it")
          .range(0.0, 1.0),
      params::field("settle_frames", &S::settle_frames, "", "camera frames skipped after the first that shows one")
          .range(0, 10),
      params::field("max_wait_s", &S::max_wait_s, "s", "a check frame not seen by the camera within this is abandoned")
          .above(0.0),
  };
  return table;
}

void CheckScheduleSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(check_schedule_parameters(), *this);
  // A check frame must be seen before it is abandoned.
  if (errors.empty() && !(max_wait_s > display_latency_s))
    errors.push_back("max_wait_s = " + std::to_string(max_wait_s) + ": must be above display_latency_s (" +
                     std::to_string(display_latency_s) + ")");
  params::throw_if_any(source, errors);
}

CheckSequencer::CheckSequencer(const CheckScheduleSettings& settings) : settings_(settings) {
  settings_.validate("check schedule");
}

FrameChoice CheckSequencer::on_content_frame(std::int64_t stamp_ns, std::int64_t now_ns) {
  const std::int64_t out_ns = std::max(now_ns, stamp_ns);
  const auto max_wait_ns = static_cast<std::int64_t>(std::llround(settings_.max_wait_s * 1e9));
  switch (phase_) {
    case Phase::idle: {
      ++content_since_check_;
      const bool due = requested_ || settings_.mode == CheckMode::dedicated ||
                       (settings_.mode == CheckMode::interleaved && content_since_check_ > settings_.period_frames);
      if (!due) return FrameChoice::content;
      requested_ = false;
      phase_ = Phase::dark_shown;
      shown_ns_ = out_ns;
      frames_after_shown_ = 0;
      return FrameChoice::dark;
    }
    case Phase::dark_shown:
      // Dark until the camera has taken the reference: content now would be in it.
      if (out_ns - shown_ns_ > max_wait_ns) {
        drop("no camera frame showed the dark frame within max_wait_s");
        return FrameChoice::content;
      }
      return FrameChoice::dark;
    case Phase::marks_due:
      phase_ = Phase::marks_drawing;
      shown_ns_ = out_ns;
      return FrameChoice::marks;
    case Phase::marks_drawing:
      if (out_ns - shown_ns_ > max_wait_ns) {
        drop("the marks could not be drawn within max_wait_s");
        return FrameChoice::content;
      }
      return FrameChoice::marks;
    case Phase::marks_shown:
      if (out_ns - shown_ns_ > max_wait_ns) {
        drop("no camera frame showed the marks within max_wait_s");
        return FrameChoice::content;
      }
      return FrameChoice::marks;
  }
  return FrameChoice::content;
}

void CheckSequencer::drop(const std::string& reason) {
  phase_ = Phase::idle;
  content_since_check_ = 0;
  ++abandoned_;
  last_abort_ = reason;
}

void CheckSequencer::marks_sent(std::int64_t out_ns) {
  if (phase_ != Phase::marks_drawing) return;
  phase_ = Phase::marks_shown;
  shown_ns_ = out_ns;
  frames_after_shown_ = 0;
}

void CheckSequencer::abort(const std::string& reason) {
  if (phase_ != Phase::idle) drop(reason);
}

CameraRole CheckSequencer::on_camera_frame(std::int64_t stamp_ns) {
  if (phase_ != Phase::dark_shown && phase_ != Phase::marks_shown) return CameraRole::none;
  const auto latency_ns = static_cast<std::int64_t>(std::llround(settings_.display_latency_s * 1e9));
  if (stamp_ns <= shown_ns_ + latency_ns) return CameraRole::none;
  if (frames_after_shown_++ < settings_.settle_frames) return CameraRole::none;
  if (phase_ == Phase::dark_shown) {
    phase_ = Phase::marks_due;
    return CameraRole::reference;
  }
  phase_ = Phase::idle;
  content_since_check_ = 0;
  ++completed_;
  return CameraRole::marks;
}

}  // namespace mpar::projection_check
