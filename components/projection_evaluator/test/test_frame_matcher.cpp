// SPDX-License-Identifier: Apache-2.0
// Stamp matching: results wait for their complete ground truth, whatever the arrival order.
#include <gtest/gtest.h>

#include <mpar/projection_evaluator/frame_matcher.hpp>

#include "test_scenes.hpp"

using namespace mpar;
using namespace mpar::projection_evaluator;

namespace {

TrackingSample sample(const std::string& method, std::int64_t stamp_ns) {
  TrackingSample s;
  s.method = method;
  s.stamp_ns = stamp_ns;
  s.frame_id = "world";
  return s;
}

// Every part of the truth of one stamp; the projector's x position tags the stamp.
void add_truth(FrameMatcher& m, std::int64_t stamp_ns, bool with_camera = true) {
  Eigen::Isometry3d T = test::frontal(1.2);
  T.translation().x() = static_cast<double>(stamp_ns) * 1e-3;
  m.add_projector_intrinsics(stamp_ns, test::projector_intrinsics());
  m.add_transform(stamp_ns, "world", "projector_optical_frame_gt", T);
  if (with_camera) m.add_transform(stamp_ns, "world", "camera_optical_frame_gt", Eigen::Isometry3d::Identity());
}

std::vector<std::int64_t> stamps(const std::vector<MatchedFrame>& frames) {
  std::vector<std::int64_t> out;
  for (const auto& f : frames) out.push_back(f.sample.stamp_ns);
  return out;
}

}  // namespace

TEST(FrameMatcher, ResultWaitsForMissingTruth) {
  FrameMatcher m;
  m.add_tracking(sample("pose/tracking", 100));
  EXPECT_TRUE(m.take_ready().empty());
  EXPECT_EQ(m.waiting(), 1u);
  // Pose and intrinsics but no camera pose yet: still incomplete.
  add_truth(m, 100, /*with_camera=*/false);
  EXPECT_TRUE(m.take_ready().empty());
  m.add_transform(100, "world", "camera_optical_frame_gt", Eigen::Isometry3d::Identity());
  const auto ready = m.take_ready();
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].sample.stamp_ns, 100);
  EXPECT_DOUBLE_EQ(ready[0].truth.T_world_projector_true->translation().x(), 0.1);
  EXPECT_EQ(m.waiting(), 0u);
  EXPECT_TRUE(m.take_ready().empty());  // matched once only
}

TEST(FrameMatcher, OutOfOrderArrivalMatchesEachToItsOwnStamp) {
  FrameMatcher m;
  m.add_tracking(sample("pose/tracking", 300));
  m.add_tracking(sample("pose/tracking", 100));
  m.add_tracking(sample("pose/tracking", 200));
  add_truth(m, 200);
  add_truth(m, 300);
  // Stamp 100 still has no truth; the others come out in arrival order.
  auto ready = m.take_ready();
  EXPECT_EQ(stamps(ready), (std::vector<std::int64_t>{300, 200}));
  EXPECT_DOUBLE_EQ(ready[0].truth.T_world_projector_true->translation().x(), 0.3);
  EXPECT_DOUBLE_EQ(ready[1].truth.T_world_projector_true->translation().x(), 0.2);
  // Truth first, result after: ready at once.
  add_truth(m, 100);
  add_truth(m, 400);
  m.add_tracking(sample("pose/tracking", 400));
  EXPECT_EQ(stamps(m.take_ready()), (std::vector<std::int64_t>{100, 400}));
}

TEST(FrameMatcher, TwoMethodsShareOneStampsTruth) {
  FrameMatcher m;
  add_truth(m, 100);
  m.add_tracking(sample("pose/tracking", 100));
  EXPECT_EQ(m.take_ready().size(), 1u);
  m.add_tracking(sample("homography/pose/tracking", 100));
  const auto ready = m.take_ready();
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].sample.method, "homography/pose/tracking");
}

TEST(FrameMatcher, OtherFramesAreIgnored) {
  TruthFrames names;
  names.world_frame = "map";
  FrameMatcher m(names);
  add_truth(m, 100);  // parent "world", not "map": only the intrinsics count
  m.add_transform(100, "map", "projector_optical_frame", Eigen::Isometry3d::Identity());  // estimated, not _gt
  m.add_tracking(sample("pose/tracking", 100));
  EXPECT_TRUE(m.take_ready().empty());
  EXPECT_EQ(m.truth_stamps(), 1u);
  m.add_transform(200, "world", "camera_optical_frame_gt", Eigen::Isometry3d::Identity());  // ignored: no entry
  EXPECT_EQ(m.truth_stamps(), 1u);
  m.add_transform(100, "map", "projector_optical_frame_gt", Eigen::Isometry3d::Identity());
  m.add_transform(100, "map", "camera_optical_frame_gt", Eigen::Isometry3d::Identity());
  EXPECT_EQ(m.take_ready().size(), 1u);
}

TEST(FrameMatcher, BufferBoundDropsTheOldest) {
  FrameMatcher m(TruthFrames{}, 3);
  for (std::int64_t s = 1; s <= 5; ++s) m.add_tracking(sample("pose/tracking", s));
  EXPECT_TRUE(m.take_ready().empty());
  EXPECT_EQ(m.waiting(), 3u);  // results 1 and 2 dropped
  for (std::int64_t s = 1; s <= 5; ++s) add_truth(m, s);
  // Truth of all five arrived before matching: 3, 4, 5 match; then the truth window keeps 3.
  EXPECT_EQ(stamps(m.take_ready()), (std::vector<std::int64_t>{3, 4, 5}));
  EXPECT_EQ(m.truth_stamps(), 3u);
  // The truth of stamps 1 and 2 is gone: late results for them wait (and are dropped in turn).
  m.add_tracking(sample("pose/tracking", 1));
  m.add_tracking(sample("pose/tracking", 4));
  EXPECT_EQ(stamps(m.take_ready()), (std::vector<std::int64_t>{4}));
  EXPECT_EQ(m.waiting(), 1u);
}
