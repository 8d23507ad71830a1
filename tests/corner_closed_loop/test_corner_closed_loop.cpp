// SPDX-License-Identifier: Apache-2.0
// Closed-loop accuracy of non-planar MPAR on the simulated corner (the paper's experiment 4
// ranges): tag pose -> ICP tracking of every depth frame against the BIM model -> rendered
// projection, composed under mpar_launch in lock-step; the evaluator measures where the BIM
// model's planned drill points truly land on each plane (simulator ground truth) and writes a
// CSV, which this test checks against the targets. A second run turns the rig away from the
// corner and back: the output goes dark, tracking is lost, and the tag re-initialises it.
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

TEST(CornerClosedLoop, Experiment4AccuracyOnEveryPlane) {
  const std::string dir = ::testing::TempDir() + "corner_closed_loop_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  const int code = run_launch({std::string(MPAR_BRINGUP_DIR) + "/sim_corner.launch.yaml", "frames:=135",
                               "output_dir:=" + dir, "ns:=/corner_test"},
                              log, 600);
  ASSERT_EQ(code, 0) << slurp(log);
  const auto table = read_csv(dir + "/projection_error.csv");
  ASSERT_EQ(table.count("pose/tracking"), 1u) << slurp(log);
  std::printf("%s\n", slurp(dir + "/projection_error.csv").c_str());
  const auto& icp = table.at("pose/tracking");
  // The product targets (issue 5: median <= 3 mm, p95 <= 8 mm at the planned points of each
  // plane) are far above what the loop measures, so the limits sit near 3x of the measured
  // figures to catch a regression. Lock-step makes them identical run to run (measured
  // 2026-12-18, 6 runs, load 3-5).
  // Every plane, distance (90-110 cm) and angle (-30, 0, +30 deg) of the sweep was measured.
  for (const char* b : {"plane/floor", "plane/wall_a", "plane/wall_b", "distance/90cm", "distance/100cm",
                        "distance/110cm", "angle/-30deg", "angle/+0deg", "angle/+30deg"}) {
    ASSERT_GT(icp.count(b), 0u) << b;
    EXPECT_GT(icp.at(b).points, 20u) << b;
    // Measured per bucket: median 0.103-0.158 mm, p95 0.236-0.363 mm (worst: plane/floor).
    EXPECT_LE(icp.at(b).median_mm, 0.48) << b;
    EXPECT_LE(icp.at(b).p95_mm, 1.1) << b;
  }
  EXPECT_LE(icp.at("all/all").median_mm, 0.42);  // measured 0.138
  EXPECT_LE(icp.at("all/all").p95_mm, 0.90);     // measured 0.295
  // Content was projected for nearly every frame: dark only while ICP re-initialises after the
  // sweep's jumps between poses (8 jumps) and before the first tag pose.
  const auto& projector = table.at("projector");
  EXPECT_GT(projector.at("frames/content").points, 115u);
}

TEST(CornerClosedLoop, ModelLeavingTheDepthViewDarkensAndTheTagReinitialises) {
  const std::string dir = ::testing::TempDir() + "corner_loss_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  // The tracker's verdicts as the pipeline publishes them (not its log): every pose/tracking
  // state in order. Lock-step waits for the pipeline, so the subscription matches long before
  // frame 30 turns the rig away.
  mpar::rt::NodeOptions o;
  o.name = "corner_loss_observer";
  o.namespace_ = "/corner_loss_test";
  auto observer = std::make_shared<mpar::rt::Node>(o);
  std::mutex m;
  std::vector<std::uint8_t> states;
  auto sub = observer->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", mpar::rt::QoS().keep_last(200), [&](const auto& msg) {
        std::lock_guard<std::mutex> l(m);
        states.push_back(msg->state());
      });
  mpar::rt::Executor executor(1);
  executor.add_node(observer);
  executor.start();
  // 15 Hz: frames 0-29 on the corner, 30-59 turned away, 60-89 back.
  const int code =
      run_launch({std::string(MPAR_BRINGUP_DIR) + "/sim_corner.launch.yaml", "frames:=90", "output_dir:=" + dir,
                  "ns:=/corner_loss_test", "rig_file:=params/sim_rig_corner_loss.yaml"},
                 log, 600);
  executor.stop();
  ASSERT_EQ(code, 0) << slurp(log);
  const auto table = read_csv(dir + "/projection_error.csv");
  const auto& projector = table.at("projector");
  // Turned away: 30 frames without the model; each answered dark.
  EXPECT_GE(projector.at("frames/fail_safe").points, 30u) << slurp(log);
  EXPECT_LE(projector.at("frames/fail_safe").points, 34u) << slurp(log);
  EXPECT_GE(projector.at("frames/content").points, 55u) << slurp(log);
  // Tracked, lost while turned away, tracked again after the tag re-initialised it.
  namespace C = mpar_msgs::msg::TrackingStatus_Constants;
  std::lock_guard<std::mutex> l(m);
  const auto first_ok = std::find(states.begin(), states.end(), C::STATE_OK);
  ASSERT_NE(first_ok, states.end()) << states.size() << " states";
  const auto lost = std::find(first_ok, states.end(), C::STATE_LOST);
  ASSERT_NE(lost, states.end()) << "never lost";
  const auto again = std::find(lost, states.end(), C::STATE_OK);
  EXPECT_NE(again, states.end()) << "not re-initialised";
  // Lost for the 30 frames turned away (measured: 90 states, 30 lost, lock-step makes it exact;
  // the upper bound allows the re-initialisation frames as the fail-safe count above does).
  const auto lost_frames = std::count(states.begin(), states.end(), C::STATE_LOST);
  std::printf("pose/tracking: %zu states, %td lost\n", states.size(), lost_frames);
  EXPECT_GE(lost_frames, 30) << lost_frames;
  EXPECT_LE(lost_frames, 34) << lost_frames;
  // Accuracy after the re-initialisation is as good as before (3x the measured p95, as above).
  EXPECT_LE(table.at("pose/tracking").at("all/all").p95_mm, 0.65);  // measured 0.207
}
