// SPDX-License-Identifier: Apache-2.0
// The check's frame schedule: which content frames are replaced, and which camera frames are the
// reference and the measured one, for the lock-step simulator (no latency), a real rig (latency,
// settle frames), cross-topic races (content before the camera frame) and abandoned checks.
#include <gtest/gtest.h>

#include <mpar/projection_check/check_sequencer.hpp>

namespace mpar::projection_check {
namespace {

constexpr std::int64_t kFrameNs = 33'333'333;

CheckScheduleSettings schedule(CheckMode mode, int period = 2) {
  CheckScheduleSettings s;
  s.mode = mode;
  s.period_frames = period;
  return s;
}

// Lock-step: camera frame k (stamp k), then the content answering it (stamp k) at sim time k.
TEST(CheckSequencer, LockStepInterleavedReplacesTwoFramesAfterEachPeriod) {
  CheckSequencer seq(schedule(CheckMode::interleaved, 2));
  std::vector<FrameChoice> shown;
  std::vector<CameraRole> roles;
  for (int k = 0; k < 10; ++k) {
    roles.push_back(seq.on_camera_frame(k * kFrameNs));
    shown.push_back(seq.on_content_frame(k * kFrameNs, k * kFrameNs));
    if (shown.back() == FrameChoice::marks) seq.marks_sent(k * kFrameNs);
  }
  using F = FrameChoice;
  using R = CameraRole;
  // Two content frames, then dark, marks; the camera frame after each shows it.
  EXPECT_EQ(shown, (std::vector<F>{F::content, F::content, F::dark, F::marks, F::content, F::content, F::dark, F::marks,
                                   F::content, F::content}));
  EXPECT_EQ(roles, (std::vector<R>{R::none, R::none, R::none, R::reference, R::marks, R::none, R::none, R::reference,
                                   R::marks, R::none}));
  EXPECT_EQ(seq.completed(), 2u);
  EXPECT_EQ(seq.abandoned(), 0u);
}

TEST(CheckSequencer, DedicatedChecksBackToBack) {
  CheckSequencer seq(schedule(CheckMode::dedicated));
  int marks = 0, content = 0;
  for (int k = 0; k < 20; ++k) {
    const CameraRole r = seq.on_camera_frame(k * kFrameNs);
    marks += r == CameraRole::marks ? 1 : 0;
    const FrameChoice c = seq.on_content_frame(k * kFrameNs, k * kFrameNs);
    content += c == FrameChoice::content ? 1 : 0;
    if (c == FrameChoice::marks) seq.marks_sent(k * kFrameNs);
  }
  EXPECT_EQ(content, 0);
  EXPECT_EQ(marks, 9);  // frames 1..19 alternate reference / marks
}

TEST(CheckSequencer, OnRequestOnlyWhenAsked) {
  CheckSequencer seq(schedule(CheckMode::on_request));
  for (int k = 0; k < 5; ++k) EXPECT_EQ(seq.on_content_frame(k * kFrameNs, k * kFrameNs), FrameChoice::content);
  seq.request();
  EXPECT_EQ(seq.on_content_frame(5 * kFrameNs, 5 * kFrameNs), FrameChoice::dark);
  EXPECT_EQ(seq.on_camera_frame(6 * kFrameNs), CameraRole::reference);
  EXPECT_EQ(seq.on_content_frame(6 * kFrameNs, 6 * kFrameNs), FrameChoice::marks);
  seq.marks_sent(6 * kFrameNs);
  EXPECT_EQ(seq.on_camera_frame(7 * kFrameNs), CameraRole::marks);
  EXPECT_EQ(seq.on_content_frame(7 * kFrameNs, 7 * kFrameNs), FrameChoice::content);
}

// The marks wait for their frame's pose: a camera frame before they went out does not show them.
TEST(CheckSequencer, MarksShowOnlyAfterTheyWentOut) {
  CheckSequencer seq(schedule(CheckMode::on_request));
  seq.request();
  EXPECT_EQ(seq.on_content_frame(0, 0), FrameChoice::dark);
  EXPECT_EQ(seq.on_camera_frame(kFrameNs), CameraRole::reference);
  EXPECT_EQ(seq.on_content_frame(kFrameNs, kFrameNs), FrameChoice::marks);  // held for its pose
  EXPECT_EQ(seq.on_camera_frame(2 * kFrameNs), CameraRole::none);           // shows nothing drawn yet
  seq.marks_sent(2 * kFrameNs + 1);
  EXPECT_EQ(seq.on_camera_frame(2 * kFrameNs), CameraRole::none);
  EXPECT_EQ(seq.on_camera_frame(3 * kFrameNs), CameraRole::marks);
}

// The content answering a camera frame can reach the node before that camera frame does (two
// topics): the projector then stays dark one frame longer, and the reference is still a frame
// that showed the dark frame.
TEST(CheckSequencer, ContentBeforeItsCameraFrameKeepsTheProjectorDark) {
  CheckSequencer seq(schedule(CheckMode::on_request));
  seq.request();
  EXPECT_EQ(seq.on_content_frame(0, 0), FrameChoice::dark);
  EXPECT_EQ(seq.on_content_frame(kFrameNs, kFrameNs), FrameChoice::dark);  // its camera frame comes later
  EXPECT_EQ(seq.on_camera_frame(kFrameNs), CameraRole::reference);
  EXPECT_EQ(seq.on_camera_frame(2 * kFrameNs), CameraRole::none);  // shows the second dark frame
  EXPECT_EQ(seq.on_content_frame(2 * kFrameNs, 2 * kFrameNs), FrameChoice::marks);
  seq.marks_sent(2 * kFrameNs);
  EXPECT_EQ(seq.on_camera_frame(3 * kFrameNs), CameraRole::marks);
}

// A real rig: frames stamped within the display latency, and the settle frames, do not count.
TEST(CheckSequencer, LatencyAndSettleFramesDelayTheRoles) {
  CheckScheduleSettings s = schedule(CheckMode::on_request);
  s.display_latency_s = 0.05;
  s.settle_frames = 1;
  CheckSequencer seq(s);
  seq.request();
  EXPECT_EQ(seq.on_content_frame(0, 10 * kFrameNs), FrameChoice::dark);  // goes out at frame 10's time
  EXPECT_EQ(seq.on_camera_frame(11 * kFrameNs), CameraRole::none);       // 33 ms < 50 ms latency
  EXPECT_EQ(seq.on_camera_frame(12 * kFrameNs), CameraRole::none);       // 67 ms: shows it, settling
  EXPECT_EQ(seq.on_camera_frame(13 * kFrameNs), CameraRole::reference);
}

TEST(CheckSequencer, AbandonedWhenNoCameraFrameComesOrOnAbort) {
  CheckScheduleSettings s = schedule(CheckMode::on_request);
  s.max_wait_s = 0.1;
  CheckSequencer seq(s);
  seq.request();
  EXPECT_EQ(seq.on_content_frame(0, 0), FrameChoice::dark);
  EXPECT_EQ(seq.on_content_frame(kFrameNs, kFrameNs), FrameChoice::dark);
  EXPECT_EQ(seq.on_content_frame(4 * kFrameNs, 4 * kFrameNs), FrameChoice::content);  // 133 ms > 100 ms
  EXPECT_EQ(seq.abandoned(), 1u);
  EXPECT_TRUE(seq.idle());
  seq.request();
  EXPECT_EQ(seq.on_content_frame(5 * kFrameNs, 5 * kFrameNs), FrameChoice::dark);
  EXPECT_EQ(seq.on_camera_frame(6 * kFrameNs), CameraRole::reference);
  EXPECT_EQ(seq.on_content_frame(6 * kFrameNs, 6 * kFrameNs), FrameChoice::marks);
  seq.abort("no pose");
  EXPECT_EQ(seq.abandoned(), 2u);
  EXPECT_EQ(seq.last_abort(), "no pose");
  EXPECT_EQ(seq.on_camera_frame(7 * kFrameNs), CameraRole::none);  // the check is gone
  EXPECT_EQ(seq.completed(), 0u);
}

TEST(CheckSequencer, RefusesBadSettings) {
  CheckScheduleSettings s;
  s.period_frames = 0;
  EXPECT_THROW(CheckSequencer{s}, std::invalid_argument);
  s = CheckScheduleSettings{};
  s.max_wait_s = 0.0;
  EXPECT_THROW(CheckSequencer{s}, std::invalid_argument);
  s = CheckScheduleSettings{};
  s.display_latency_s = 0.6;
  s.max_wait_s = 0.5;  // every check would be abandoned before it is seen
  EXPECT_THROW(CheckSequencer{s}, std::invalid_argument);
}

}  // namespace
}  // namespace mpar::projection_check
