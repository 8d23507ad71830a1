// SPDX-License-Identifier: Apache-2.0
// CameraInfoMatcher: detections held for the camera_info of their stamp, bounded by a deadline;
// times are given explicitly (no clock, no sleeps).
#include <gtest/gtest.h>

#include "mpar/planar_pose/camera_info_matcher.hpp"
#include "synthetic_view.hpp"

namespace mpar::planar_pose {
namespace {

constexpr std::int64_t kMs = 1000000;
constexpr std::int64_t kWait = 200 * kMs;

CameraInfoMatcher::Frame frame(std::int64_t stamp_ns) {
  CameraInfoMatcher::Frame f;
  f.stamp_ns = stamp_ns;
  return f;
}

CameraInfo camera(double fx) {
  CameraInfo c = testing::test_camera();
  c.K(0, 0) = fx;
  return c;
}

}  // namespace

TEST(CameraInfoMatcher, DetectionsBeforeTheirCameraInfoAreHeldUntilItComes) {
  CameraInfoMatcher m(kWait);
  EXPECT_TRUE(m.add_frame(frame(1000 * kMs), 0).empty());
  EXPECT_EQ(m.held(), 1u);
  EXPECT_TRUE(m.expire(kWait - 1).empty()) << "released before its deadline";
  const auto ready = m.add_camera_info(1000 * kMs, camera(1000));
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].frame.stamp_ns, 1000 * kMs);
  ASSERT_TRUE(ready[0].camera);
  EXPECT_EQ(ready[0].camera->K(0, 0), 1000);
  EXPECT_FALSE(ready[0].timed_out);
  EXPECT_TRUE(m.per_frame());
  // From now on a frame with its camera_info already in is answered at once.
  m.add_camera_info(1033 * kMs, camera(1000));
  EXPECT_EQ(m.add_frame(frame(1033 * kMs), 10 * kMs).size(), 1u);
}

TEST(CameraInfoMatcher, WithoutAnyCameraInfoTheFrameIsAnsweredAtItsDeadline) {
  CameraInfoMatcher m(kWait);
  m.add_frame(frame(5 * kMs), 100 * kMs);
  EXPECT_TRUE(m.expire(100 * kMs + kWait - 1).empty());
  const auto ready = m.expire(100 * kMs + kWait);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_FALSE(ready[0].camera);
  EXPECT_TRUE(ready[0].timed_out);
  EXPECT_EQ(m.held(), 0u);
}

TEST(CameraInfoMatcher, PerFrameCameraInfoChangesAreTakenByStamp) {
  CameraInfoMatcher m(kWait);
  m.add_camera_info(1 * kMs, camera(1000));
  ASSERT_EQ(m.add_frame(frame(1 * kMs), 0).size(), 1u);
  // The next frame's detections come first and its camera_info (a new calibration) after: held,
  // then answered with the new one, not the old.
  EXPECT_TRUE(m.add_frame(frame(2 * kMs), 0).empty());
  const auto ready = m.add_camera_info(2 * kMs, camera(800));
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].camera->K(0, 0), 800);
  // A frame whose camera_info was lost: a newer camera_info releases it with the one before it.
  EXPECT_TRUE(m.add_frame(frame(3 * kMs), 0).empty());
  EXPECT_TRUE(m.add_frame(frame(4 * kMs), 0).empty()) << "keeps the order behind the held frame";
  const auto later = m.add_camera_info(4 * kMs, camera(700));
  ASSERT_EQ(later.size(), 2u);
  EXPECT_EQ(later[0].frame.stamp_ns, 3 * kMs);
  EXPECT_EQ(later[0].camera->K(0, 0), 800);
  EXPECT_EQ(later[1].frame.stamp_ns, 4 * kMs);
  EXPECT_EQ(later[1].camera->K(0, 0), 700);
  // Per-frame camera_info that stops: the held frame gets the newest at its deadline.
  m.add_frame(frame(5 * kMs), 0);
  const auto late = m.expire(kWait);
  ASSERT_EQ(late.size(), 1u);
  EXPECT_TRUE(late[0].timed_out);
  EXPECT_EQ(late[0].camera->K(0, 0), 700);
}

TEST(CameraInfoMatcher, ALatchedCameraInfoServesEveryFrameWithoutHolding) {
  CameraInfoMatcher m(kWait);
  m.add_camera_info(0, camera(1000));  // e.g. a driver that publishes it once, unstamped
  for (std::int64_t t = 1; t < 5; ++t) {
    const auto ready = m.add_frame(frame(t * 33 * kMs), 0);
    ASSERT_EQ(ready.size(), 1u);
    EXPECT_FALSE(ready[0].timed_out);
  }
  EXPECT_FALSE(m.per_frame());
}

TEST(CameraInfoMatcher, HoldingIsBoundedInCountAndZeroWaitHoldsNothing) {
  CameraInfoMatcher m(kWait, 3);
  std::size_t answered = 0;
  for (std::int64_t t = 1; t <= 5; ++t) answered += m.add_frame(frame(t), 0).size();
  EXPECT_EQ(m.held(), 3u);
  EXPECT_EQ(answered, 2u);
  CameraInfoMatcher now(0);
  const auto ready = now.add_frame(frame(1), 0);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_TRUE(ready[0].timed_out);
  EXPECT_THROW(CameraInfoMatcher(-1), std::invalid_argument);
}

TEST(CameraInfoMatcher, SameCalibrationComparesSizeIntrinsicsAndDistortion) {
  const CameraInfo a = camera(1000);
  CameraInfo b = a;
  b.camera_name = "renamed";
  EXPECT_TRUE(same_calibration(a, b));
  b.width_px = 640;
  EXPECT_FALSE(same_calibration(a, b));
  b = a;
  b.D = {0.1, 0, 0, 0, 0};
  EXPECT_FALSE(same_calibration(a, b));
  EXPECT_FALSE(same_calibration(a, camera(999)));
}

}  // namespace mpar::planar_pose
