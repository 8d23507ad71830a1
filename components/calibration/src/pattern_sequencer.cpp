// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/pattern_sequencer.hpp"

#include <stdexcept>
#include <string>

namespace mpar::calibration {

PatternSequencer::PatternSequencer(int image_count, int settle_frames)
    : image_count_(image_count), settle_frames_(settle_frames) {
  if (image_count < 1)
    throw std::invalid_argument("PatternSequencer: image_count = " + std::to_string(image_count) + ": must be >= 1");
  if (settle_frames < 0)
    throw std::invalid_argument("PatternSequencer: settle_frames = " + std::to_string(settle_frames) +
                                ": must be >= 0");
}

void PatternSequencer::note_shown(std::int64_t stamp_ns) {
  if (done() || shown_) return;
  shown_ = true;
  shown_stamp_ns_ = stamp_ns;
  frames_after_shown_ = 0;
}

bool PatternSequencer::offer(std::int64_t frame_stamp_ns) {
  if (done() || !shown_ || frame_stamp_ns <= shown_stamp_ns_) return false;
  if (frames_after_shown_++ < settle_frames_) return false;
  shown_ = false;
  ++current_;
  if (current_ >= image_count_) current_ = -1;
  return true;
}

void PatternSequencer::restart() {
  current_ = 0;
  shown_ = false;
  frames_after_shown_ = 0;
}

}  // namespace mpar::calibration
