// SPDX-License-Identifier: Apache-2.0
// The evaluator core end to end on hand-built input: truth and results in, per-frame errors,
// table, report and CSV out.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <mpar/projection_evaluator/evaluator.hpp>

#include "test_scenes.hpp"

using namespace mpar;
using namespace mpar::projection_evaluator;

namespace {

constexpr double kDistance_m = 1.2;

EvaluatorSettings two_methods() {
  EvaluatorSettings s;
  s.methods = {"pose/tracking", "homography/pose/tracking"};
  return s;
}

// Four corners of a 0.4 m x 0.2 m item on the wall, one point outside the projector image
// and one behind a small box in front of the wall.
std::vector<PlannedPoint> planned() {
  return {{{-0.2, -0.1, 0.0}, "wall"}, {{0.2, -0.1, 0.0}, "wall"}, {{0.2, 0.1, 0.0}, "wall"},
          {{-0.2, 0.1, 0.0}, "wall"},  {{1.9, 0.0, 0.0}, "wall"},  {{0.3, 0.0, 0.0}, ""}};
}

const Eigen::Vector3d kOccluder(0.15, 0.0, 0.6);  // on the ray from (0, 0, 1.2) to (0.3, 0, 0)

void add_truth(Evaluator& e, std::int64_t stamp_ns) {
  e.add_true_projector_intrinsics(stamp_ns, test::projector_intrinsics());
  e.add_true_transform(stamp_ns, "world", "projector_optical_frame_gt", test::frontal(kDistance_m));
  e.add_true_transform(stamp_ns, "world", "camera_optical_frame_gt", Eigen::Isometry3d::Identity());
}

TrackingSample shifted(const std::string& method, std::int64_t stamp_ns, double shift_x_m) {
  TrackingSample s;
  s.method = method;
  s.stamp_ns = stamp_ns;
  s.frame_id = "world";
  s.T_world_projector_estimated = test::frontal(kDistance_m);
  s.T_world_projector_estimated.translation().x() += shift_x_m;
  return s;
}

}  // namespace

TEST(Evaluator, WaitsForTheGivenCalibration) {
  Evaluator e(two_methods(), test::wall(&kOccluder), planned());
  add_truth(e, 100);
  e.add_tracking(shifted("pose/tracking", 100, 0.001));
  EXPECT_TRUE(e.evaluate_ready().empty());
  e.set_given_intrinsics(test::projector_intrinsics());
  EXPECT_EQ(e.evaluate_ready().size(), 1u);
}

TEST(Evaluator, KnownShiftGivesItsErrorAtTheCountedPoints) {
  Evaluator e(two_methods(), test::wall(&kOccluder), planned());
  e.set_given_intrinsics(test::projector_intrinsics());
  e.add_tracking(shifted("pose/tracking", 100, 0.001));  // before its truth
  add_truth(e, 100);
  const auto results = e.evaluate_ready();
  ASSERT_EQ(results.size(), 1u);
  const FrameResult& r = results[0];
  EXPECT_EQ(r.method, "pose/tracking");
  EXPECT_EQ(r.stamp_ns, 100);
  EXPECT_EQ(r.frame_id, "world");
  EXPECT_EQ(r.outcome.code, Code::ok);
  EXPECT_EQ(r.bucket.distance_label, "120cm");
  EXPECT_EQ(r.bucket.angle_label, "+0deg");
  // The four corners count; the point outside the image and the hidden one do not.
  ASSERT_EQ(r.points.size(), 4u);
  for (const auto& p : r.points) EXPECT_NEAR(p.error_m, 0.001, 1e-12);
  EXPECT_NEAR(r.median_m, 0.001, 1e-12);
  EXPECT_NEAR(r.p95_m, 0.001, 1e-12);
  const auto rows = e.table().rows();
  ASSERT_EQ(rows.size(), 4u);  // all, angle, distance, plane
  EXPECT_EQ(rows[0].by + "/" + rows[0].bucket, "all/all");
  EXPECT_EQ(rows[1].by + "/" + rows[1].bucket, "angle/+0deg");
  EXPECT_EQ(rows[2].by + "/" + rows[2].bucket, "distance/120cm");
  EXPECT_EQ(rows[3].by + "/" + rows[3].bucket, "plane/wall");
  for (const auto& row : rows) EXPECT_EQ(row.stats.points, 4u);
}

TEST(Evaluator, LostFramesAreCountedNotMeasured) {
  Evaluator e(two_methods(), test::wall(), planned());
  e.set_given_intrinsics(test::projector_intrinsics());
  add_truth(e, 100);
  add_truth(e, 200);
  TrackingSample lost = shifted("pose/tracking", 200, 0.0);
  lost.lost = true;
  e.add_tracking(shifted("pose/tracking", 100, 0.002));
  e.add_tracking(lost);
  const auto results = e.evaluate_ready();
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].outcome.code, Code::ok);
  EXPECT_EQ(results[1].outcome.code, Code::not_initialised);
  EXPECT_TRUE(results[1].points.empty());
  EXPECT_TRUE(std::isnan(results[1].median_m));
  EXPECT_EQ(e.frames_evaluated("pose/tracking"), 2u);
  EXPECT_EQ(e.frames_lost("pose/tracking"), 1u);
  EXPECT_EQ(e.frames_evaluated("homography/pose/tracking"), 0u);
}

TEST(Evaluator, ReportAndCsv) {
  Evaluator e(two_methods(), test::wall(&kOccluder), planned());
  e.set_given_intrinsics(test::projector_intrinsics());
  for (std::int64_t stamp : {100, 200}) add_truth(e, stamp);
  e.add_tracking(shifted("pose/tracking", 100, 0.001));
  e.add_tracking(shifted("pose/tracking", 200, 0.003));
  e.add_tracking(shifted("homography/pose/tracking", 100, -0.002));
  ASSERT_EQ(e.evaluate_ready().size(), 3u);
  e.count_projector_frame(true);
  e.count_projector_frame(true);
  e.count_projector_frame(false);
  // pose/tracking: four points at 1 mm and four at 3 mm: median 2 mm (ranks 3 and 4), p95 at
  // rank 6.65 of 8 -> 3 mm, max 3 mm. homography: four at 2 mm.
  const std::string csv = e.csv();
  EXPECT_EQ(csv,
            "method,by,bucket,points,median_mm,p95_mm,max_mm\n"
            "homography/pose/tracking,all,all,4,2,2,2\n"
            "homography/pose/tracking,angle,+0deg,4,2,2,2\n"
            "homography/pose/tracking,distance,120cm,4,2,2,2\n"
            "homography/pose/tracking,plane,wall,4,2,2,2\n"
            "pose/tracking,all,all,8,2,3,3\n"
            "pose/tracking,angle,+0deg,8,2,3,3\n"
            "pose/tracking,distance,120cm,8,2,3,3\n"
            "pose/tracking,plane,wall,8,2,3,3\n"
            "projector,frames,content,2,0,0,0\n"
            "projector,frames,fail_safe,1,0,0,0\n")
      << csv;
  const std::string report = e.report();
  EXPECT_NE(report.find("pose/tracking: 2 frames evaluated, 0 lost; median 2.00 mm, p95 3.00 mm\n"), std::string::npos)
      << report;
  EXPECT_NE(report.find("homography/pose/tracking: 1 frames evaluated, 0 lost; median 2.00 mm, p95 2.00 mm\n"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("projector: 2 frames with content, 1 fail-safe frames\n"), std::string::npos) << report;
  EXPECT_NE(report.find(e.table().format()), std::string::npos) << report;
  const std::string status = e.status_line(1.3);
  EXPECT_EQ(status.rfind("[evaluator] t=1.3s 120cm ", 0), 0u) << status;
  EXPECT_NE(status.find("pose/tracking: 2 frames, 0 lost, median 3.00 mm"), std::string::npos) << status;
}

TEST(Evaluator, BadInputIsRefusedWithTheRule) {
  EvaluatorSettings none;
  none.methods.clear();
  EXPECT_THROW(Evaluator(none, test::wall(), planned()), std::invalid_argument);
  EvaluatorSettings parallel = two_methods();
  parallel.buckets.normal_world = parallel.buckets.up_world;
  EXPECT_THROW(Evaluator(parallel, test::wall(), planned()), std::invalid_argument);
  Evaluator e(two_methods(), test::wall(), planned());
  try {
    e.add_tracking(shifted("tag/pose/tracking", 100, 0.0));
    FAIL() << "unknown method accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_STREQ(ex.what(), "tracking sample of method 'tag/pose/tracking', which is not in tracking_topics");
  }
}
