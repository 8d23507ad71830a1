// SPDX-License-Identifier: Apache-2.0
// PatternSequencer: which camera frame is the capture of which projector image, by stamps.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "mpar/calibration/pattern_sequencer.hpp"

namespace mpar::calibration {
namespace {

// The simulated rig in lock-step: frame k+1 is rendered with the image that answered frame k.
TEST(PatternSequencer, LockStepCapturesTheFrameAfterTheAnsweredOne) {
  PatternSequencer seq(3, 0);
  std::vector<int> captured_frames;
  for (int k = 0; k < 10 && !seq.done(); ++k) {
    const std::int64_t stamp = 1000 + k * 33;
    if (seq.offer(stamp)) captured_frames.push_back(k);
    if (!seq.done()) seq.note_shown(stamp);
  }
  // Frame 0 answers with image 0 (nothing shown before it): frames 1, 2, 3 are the captures.
  EXPECT_EQ(captured_frames, (std::vector<int>{1, 2, 3}));
  EXPECT_TRUE(seq.done());
  EXPECT_EQ(seq.current(), -1);
}

// A realtime camera: settle frames are skipped after each image change; frames stamped at or
// before the image was shown (still in flight) never count.
TEST(PatternSequencer, SettleFramesAndOlderStampsAreSkipped) {
  PatternSequencer seq(2, 2);
  seq.note_shown(100);
  EXPECT_FALSE(seq.offer(90));   // exposed before the image was shown
  EXPECT_FALSE(seq.offer(100));  // the frame the image answered
  seq.note_shown(133);           // republished with a newer stamp: the first stamp holds
  EXPECT_FALSE(seq.offer(133));  // settle 1 (after 100)
  EXPECT_FALSE(seq.offer(166));  // settle 2
  EXPECT_EQ(seq.current(), 0);
  EXPECT_TRUE(seq.offer(200));  // capture of image 0
  EXPECT_EQ(seq.current(), 1);
  EXPECT_FALSE(seq.offer(233));  // image 1 not shown yet: nothing counts
  seq.note_shown(233);
  EXPECT_FALSE(seq.offer(266));
  EXPECT_FALSE(seq.offer(300));
  EXPECT_TRUE(seq.offer(333));
  EXPECT_TRUE(seq.done());
  EXPECT_FALSE(seq.offer(366));
  seq.restart();
  EXPECT_EQ(seq.current(), 0);
}

TEST(PatternSequencer, InvalidCountsThrow) {
  EXPECT_THROW(PatternSequencer(0, 0), std::invalid_argument);
  EXPECT_THROW(PatternSequencer(3, -1), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::calibration
