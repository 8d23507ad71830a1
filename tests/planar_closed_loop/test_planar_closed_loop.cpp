// SPDX-License-Identifier: Apache-2.0
// Closed-loop accuracy of planar MPAR on the simulated rig (the paper's experiment 3 ranges):
// the composed pipeline runs under mpar_launch in lock-step; the evaluator measures where the
// content corners truly land and writes a CSV, which this test checks against the targets.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <mutex>
#include <vector>

#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/runtime/executor.hpp>

#include "../support/closed_loop.hpp"

using mpar_test::read_csv;
using mpar_test::Row;
using mpar_test::run_launch;
using mpar_test::slurp;

TEST(PlanarClosedLoop, Experiment3AccuracyBothMethods) {
  const std::string dir = ::testing::TempDir() + "planar_closed_loop_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  const int code = run_launch({std::string(MPAR_BRINGUP_DIR) + "/sim_planar.launch.yaml", "frames:=324",
                               "output_dir:=" + dir, "ns:=/closed_loop_test"},
                              log, 600);
  ASSERT_EQ(code, 0) << slurp(log);
  const auto table = read_csv(dir + "/projection_error.csv");
  ASSERT_EQ(table.count("pose/tracking"), 1u) << slurp(log);
  ASSERT_EQ(table.count("homography/pose/tracking"), 1u) << slurp(log);
  std::printf("%s\n", slurp(dir + "/projection_error.csv").c_str());

  // The projector showed the content (not the fail-safe) for nearly every frame: only the
  // first frames before tracking starts, and pose jumps between sweep poses, may be dark.
  const auto& projector = table.at("projector");
  EXPECT_GT(projector.at("frames/content").points, 300u);
  EXPECT_LT(projector.at("frames/fail_safe").points, 10u);

  // Every distance 90..140 cm and angle -40..+40 deg of the sweep was measured.
  for (const char* d : {"90cm", "100cm", "110cm", "120cm", "130cm", "140cm"}) {
    EXPECT_GT(table.at("pose/tracking").count(std::string("distance/") + d), 0u) << d;
  }
  for (const char* a : {"-40deg", "-20deg", "+0deg", "+20deg", "+40deg"}) {
    EXPECT_GT(table.at("pose/tracking").count(std::string("angle/") + a), 0u) << a;
  }
  // The product targets (issue 4: median <= 1.0 mm, p95 <= 3.0 mm) are far above what the loop
  // measures, so the limits sit near 3x of the measured figures to catch a regression. Lock-step
  // makes the refined figures identical run to run (measured 2026-12-18, 8 runs, load 3-5).
  const Row refined = table.at("pose/tracking").at("all/all");
  EXPECT_GT(refined.points, 1000u);
  EXPECT_LE(refined.median_mm, 0.33);  // measured 0.108
  EXPECT_LE(refined.p95_mm, 0.85);     // measured 0.281
  // The paper's homography method, measured in the same run; its figures vary a little between
  // runs (5168-5184 points evaluated, one frame more or less).
  const Row homography = table.at("homography/pose/tracking").at("all/all");
  EXPECT_GT(homography.points, 1000u);
  EXPECT_LE(homography.median_mm, 0.45);  // measured 0.148-0.149
}

TEST(PlanarClosedLoop, OccludedTagsDarkenTheProjectorAndTrackingRecovers) {
  const std::string dir = ::testing::TempDir() + "planar_occlusion_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  // The tracker's verdicts as published (not its log), in order; lock-step waits for the
  // pipeline, so the subscription matches long before the occlusion.
  mpar::rt::NodeOptions o;
  o.name = "occlusion_observer";
  o.namespace_ = "/occlusion_test";
  auto observer = std::make_shared<mpar::rt::Node>(o);
  std::mutex m;
  std::vector<std::uint8_t> states;
  auto sub = observer->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", mpar::rt::QoS().keep_last(300), [&](const auto& msg) {
        std::lock_guard<std::mutex> l(m);
        states.push_back(msg->state());
      });
  mpar::rt::Executor executor(1);
  executor.add_node(observer);
  executor.start();
  // Sim time 4..5 s is frames 120..149 of the 30 Hz sweep.
  const int code = run_launch({std::string(MPAR_BRINGUP_DIR) + "/sim_planar.launch.yaml", "frames:=240",
                               "output_dir:=" + dir, "ns:=/occlusion_test", "occlusion_intervals_s:=[4.0, 5.0]"},
                              log, 600);
  executor.stop();
  ASSERT_EQ(code, 0) << slurp(log);
  const auto table = read_csv(dir + "/projection_error.csv");
  const auto& projector = table.at("projector");
  // 30 occluded frames: each is answered with a dark frame (tracking is lost at once, well
  // within the 0.15 s staleness bound), and content comes back for the 90 frames after.
  EXPECT_GE(projector.at("frames/fail_safe").points, 28u);
  EXPECT_LE(projector.at("frames/fail_safe").points, 34u);
  EXPECT_GE(projector.at("frames/content").points, 200u);
  // Tracked, lost for exactly the 30 occluded frames (lock-step), tracked again.
  namespace C = mpar_msgs::msg::TrackingStatus_Constants;
  std::lock_guard<std::mutex> l(m);
  EXPECT_EQ(states.size(), 240u);
  EXPECT_EQ(std::count(states.begin(), states.end(), C::STATE_LOST), 30);
  const auto lost = std::find(states.begin(), states.end(), C::STATE_LOST);
  ASSERT_NE(lost, states.end());
  EXPECT_NE(std::find(states.begin(), lost, C::STATE_OK), lost) << "not tracked before the occlusion";
  EXPECT_NE(std::find(lost, states.end(), C::STATE_OK), states.end()) << "not tracked again after it";
  // Accuracy after recovery is as good as before (3x the measured p95, as above).
  EXPECT_LE(table.at("pose/tracking").at("all/all").p95_mm, 0.80);  // measured 0.269
}
