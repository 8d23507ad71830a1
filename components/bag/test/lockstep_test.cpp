// SPDX-License-Identifier: Apache-2.0
// Lock-step bookkeeping: answers are matched to frames by stamp (issue 11, item 6), so a late
// answer never acknowledges a later frame; and the header-stamp / schema helpers it relies on.
#include <gtest/gtest.h>

#include "cdr.hpp"
#include "mpar/bag/lockstep.hpp"

namespace mpar::bag {
namespace {

TEST(LockstepBook, InOrderAnswersAcknowledgeTheirOwnFrames) {
  LockstepBook book;
  EXPECT_TRUE(book.done_waiting()) << "nothing played yet";
  for (std::int64_t stamp = 100; stamp < 105; ++stamp) {
    book.frame_played(stamp);
    EXPECT_FALSE(book.done_waiting());
    EXPECT_EQ(book.pending_stamp(), stamp);
    EXPECT_EQ(book.on_ack(stamp), AckKind::kAnswer);
    EXPECT_TRUE(book.done_waiting());
  }
  EXPECT_EQ(book.counts().frames, 5U);
  EXPECT_EQ(book.counts().answered, 5U);
  EXPECT_EQ(book.counts().timed_out + book.counts().late + book.counts().duplicate + book.counts().unknown, 0U);
}

TEST(LockstepBook, LateAnswerAfterATimeoutNeverAcknowledgesTheNextFrame) {
  LockstepBook book;
  book.frame_played(1000);
  book.timed_out();
  EXPECT_TRUE(book.done_waiting());
  book.frame_played(2000);
  // The answer of frame 1000 arrives while 2000 is waited for: late, and 2000 still waits.
  EXPECT_EQ(book.on_ack(1000), AckKind::kLate);
  EXPECT_FALSE(book.done_waiting());
  EXPECT_EQ(book.pending_stamp(), 2000);
  EXPECT_EQ(book.on_ack(2000), AckKind::kAnswer);
  EXPECT_TRUE(book.done_waiting());
  // Every later frame again waits for its own answer.
  for (std::int64_t stamp = 3000; stamp <= 6000; stamp += 1000) {
    book.frame_played(stamp);
    EXPECT_EQ(book.on_ack(stamp - 1000), AckKind::kDuplicate) << "the previous frame's answer again";
    EXPECT_FALSE(book.done_waiting()) << stamp;
    EXPECT_EQ(book.on_ack(stamp), AckKind::kAnswer);
  }
  // A second late answer of the timed-out frame is a duplicate, not a second late one.
  EXPECT_EQ(book.on_ack(1000), AckKind::kDuplicate);
  EXPECT_EQ(book.counts().frames, 6U);
  EXPECT_EQ(book.counts().answered, 5U);
  EXPECT_EQ(book.counts().timed_out, 1U);
  EXPECT_EQ(book.counts().late, 1U);
  EXPECT_EQ(book.counts().duplicate, 5U);
  EXPECT_EQ(book.counts().unknown, 0U);
}

TEST(LockstepBook, DuplicateAnswerIsCountedAndDoesNotAnswerTheNextFrame) {
  LockstepBook book;
  book.frame_played(7);
  EXPECT_EQ(book.on_ack(7), AckKind::kAnswer);
  EXPECT_EQ(book.on_ack(7), AckKind::kDuplicate);
  book.frame_played(8);
  EXPECT_EQ(book.on_ack(7), AckKind::kDuplicate);
  EXPECT_FALSE(book.done_waiting());
  EXPECT_EQ(book.counts().duplicate, 2U);
  EXPECT_EQ(book.counts().answered, 1U);
}

TEST(LockstepBook, AnswerWithAnUnknownStampIsCountedAndIgnored) {
  LockstepBook book;
  EXPECT_EQ(book.on_ack(5), AckKind::kUnknown) << "before any frame";
  book.frame_played(10);
  EXPECT_EQ(book.on_ack(11), AckKind::kUnknown) << "a stamp not played (yet)";
  EXPECT_EQ(book.on_ack(-10), AckKind::kUnknown);
  EXPECT_FALSE(book.done_waiting());
  EXPECT_EQ(book.on_ack(10), AckKind::kAnswer);
  EXPECT_EQ(book.counts().unknown, 3U);
}

TEST(LockstepBook, FramePlayedWhileAnotherIsWaitingCountsItAsTimedOut) {
  LockstepBook book;
  book.frame_played(1);
  book.frame_played(2);
  EXPECT_EQ(book.counts().timed_out, 1U);
  EXPECT_EQ(book.on_ack(1), AckKind::kLate);
  EXPECT_EQ(book.on_ack(2), AckKind::kAnswer);
}

TEST(LockstepBook, ForgetsFramesBeyondItsHistory) {
  LockstepBook book(2);
  book.frame_played(1);
  book.timed_out();
  book.frame_played(2);
  book.timed_out();
  book.frame_played(3);
  EXPECT_EQ(book.on_ack(1), AckKind::kUnknown) << "frame 1 is older than the 2 remembered";
  EXPECT_EQ(book.on_ack(2), AckKind::kLate);
  EXPECT_EQ(book.on_ack(3), AckKind::kAnswer);
}

TEST(LockstepBook, AStampPlayedAgainInALoopIsANewFrame) {
  LockstepBook book;
  book.frame_played(1);
  EXPECT_EQ(book.on_ack(1), AckKind::kAnswer);
  book.frame_played(2);
  EXPECT_EQ(book.on_ack(2), AckKind::kAnswer);
  book.frame_played(1);  // second pass of the loop
  EXPECT_FALSE(book.done_waiting());
  EXPECT_EQ(book.on_ack(1), AckKind::kAnswer);
  EXPECT_EQ(book.counts().frames, 3U);
  EXPECT_EQ(book.counts().answered, 3U);
}

TEST(HeaderStamp, ReadsSecAndNanosecAfterTheEncapsulation) {
  // Hand-written: CDR_LE encapsulation, sec = 1700000000 (0x6553F100), nanosec = 123456789
  // (0x075BCD15), then the frame_id string "cam" (length 4 incl. NUL).
  const std::uint8_t le[] = {0x00, 0x01, 0x00, 0x00, 0x00, 0xF1, 0x53, 0x65, 0x15, 0xCD,
                             0x5B, 0x07, 0x04, 0x00, 0x00, 0x00, 'c',  'a',  'm',  0x00};
  EXPECT_EQ(header_stamp_ns(le, sizeof le), 1700000000LL * 1000000000LL + 123456789);
  const std::uint8_t be[] = {0x00, 0x00, 0x00, 0x00, 0x65, 0x53, 0xF1, 0x00, 0x07, 0x5B, 0xCD, 0x15};
  EXPECT_EQ(header_stamp_ns(be, sizeof be), 1700000000LL * 1000000000LL + 123456789);
  // sec = -1, nanosec = 5: -1 s + 5 ns (builtin_interfaces/Time counts nanosec forward).
  const std::uint8_t negative[] = {0x00, 0x01, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0x05, 0x00, 0x00, 0x00};
  EXPECT_EQ(header_stamp_ns(negative, sizeof negative), -999999995LL);
}

TEST(HeaderStamp, WhatTheTestCdrWriterWritesForAnImageHeader) {
  testing::CdrWriter w;
  w.i32(42);
  w.u32(500000000);
  w.string("camera_optical_frame");
  w.u32(480);
  const auto& b = w.data();
  EXPECT_EQ(header_stamp_ns(b.data(), b.size()), 42500000000LL);
}

TEST(HeaderStamp, RejectsShortOtherEncapsulationsAndBadNanoseconds) {
  const std::uint8_t short_body[] = {0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_FALSE(header_stamp_ns(short_body, sizeof short_body));
  EXPECT_FALSE(header_stamp_ns(nullptr, 0));
  const std::uint8_t pl_cdr[] = {0x00, 0x03, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_FALSE(header_stamp_ns(pl_cdr, sizeof pl_cdr)) << "parameter-list CDR is not read";
  const std::uint8_t not_cdr[] = {0x01, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_FALSE(header_stamp_ns(not_cdr, sizeof not_cdr));
  // nanosec = 1000000000 (0x3B9ACA00): not a valid builtin_interfaces/Time.
  const std::uint8_t bad_ns[] = {0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0xCA, 0x9A, 0x3B};
  EXPECT_FALSE(header_stamp_ns(bad_ns, sizeof bad_ns));
}

TEST(FirstFieldIsHeader, SkipsCommentsAndConstants) {
  EXPECT_TRUE(first_field_is_header("# An image\n\nstd_msgs/Header header # time of capture\nuint32 height\n"));
  EXPECT_TRUE(first_field_is_header("uint8 MODE_A=1\nuint8 MODE_B = 2\nHeader header\nuint8 mode\n"));
  EXPECT_TRUE(first_field_is_header("std_msgs/msg/Header header\n"));
  EXPECT_FALSE(first_field_is_header("builtin_interfaces/Time clock\n")) << "rosgraph_msgs/Clock";
  EXPECT_FALSE(first_field_is_header("geometry_msgs/TransformStamped[] transforms\n")) << "tf2_msgs/TFMessage";
  EXPECT_FALSE(first_field_is_header("uint32 height\nstd_msgs/Header header\n")) << "a header, but not first";
  EXPECT_FALSE(first_field_is_header(""));
  EXPECT_FALSE(first_field_is_header("# only a comment\n"));
}

}  // namespace
}  // namespace mpar::bag
