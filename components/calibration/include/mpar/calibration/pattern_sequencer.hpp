// SPDX-License-Identifier: Apache-2.0
#pragma once

// Frame-exact pairing of projector images with the camera frames that show them, by stamps only,
// so that the same rule holds on the simulated rig in lock-step and on hardware. Middleware-free.

#include <cstdint>

namespace mpar::calibration {

/// Steps through `image_count` projector images. The caller shows image current() stamped with
/// the stamp of the newest camera frame it has (note_shown). A camera frame stamped after that
/// stamp may still have been exposed before the projector changed (the exposure was under way,
/// the projector has a frame of latency): the first `settle_frames` such frames are skipped and
/// the next one is the capture of the image. On the simulated rig in lock-step the sim renders the
/// frame after the one a projector image answers with that image, so settle_frames = 0 is exact;
/// a realtime camera needs the projector's latency in frames (typically 2-3).
class PatternSequencer {
 public:
  /// Throws std::invalid_argument for image_count < 1 or settle_frames < 0.
  PatternSequencer(int image_count, int settle_frames);

  /// The image to show, or -1 when every image has its capture.
  int current() const { return current_; }
  bool done() const { return current_ < 0; }
  int image_count() const { return image_count_; }

  /// The caller published image current() stamped `stamp_ns` (the newest camera frame's stamp).
  /// Republishing the same image with a newer stamp keeps the first stamp: frames after it count.
  void note_shown(std::int64_t stamp_ns);

  /// Offers a camera frame. True when it is the capture of image current() (which then advances);
  /// false for frames stamped at or before the image was shown, and for settle frames.
  bool offer(std::int64_t frame_stamp_ns);

  /// Starts over at image 0.
  void restart();

 private:
  int image_count_;
  int settle_frames_;
  int current_ = 0;
  bool shown_ = false;
  std::int64_t shown_stamp_ns_ = 0;
  int frames_after_shown_ = 0;
};

}  // namespace mpar::calibration
