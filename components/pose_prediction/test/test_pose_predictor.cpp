// SPDX-License-Identifier: Apache-2.0
// Known motions with late, noisy vision (40 ms delay, 0.5 mm / 0.05 deg) predicted 50 ms ahead:
// the error at the photon time for vision only and with odometry, covariance consistency (NEES)
// and the horizon bound.
#include <gtest/gtest.h>

#include <cstdio>

#include "motion.hpp"
#include "mpar/pose_prediction/pose_predictor.hpp"

namespace mpar::pose_prediction {
namespace {

PredictorSettings run_settings() {
  PredictorSettings s;
  s.vision_sigma_position_m = 0.0005;
  s.vision_sigma_rotation_deg = 0.05;
  return s;
}

struct Figures {
  double median_mm, p95_mm, max_mm, axis_median_mm;
  int odometry, vision, unusable;
};

Figures figures(const test::RunConfig& c, const char* label) {
  const test::RunResult r = test::run(c, run_settings());
  Figures f{test::percentile(r.error_mm, 0.5),
            test::percentile(r.error_mm, 0.95),
            test::percentile(r.error_mm, 1.0),
            test::percentile(r.axis_error_mm, 0.5),
            r.from_odometry,
            r.from_vision,
            r.unusable};
  std::printf(
      "%-34s position median %.3f p95 %.3f max %.3f mm; axis@1m median %.3f mm; odometry %d vision %d "
      "unusable %d; mean NEES %.2f\n",
      label, f.median_mm, f.p95_mm, f.max_mm, f.axis_median_mm, f.odometry, f.vision, f.unusable, test::mean(r.nees));
  return f;
}

test::RunConfig config(test::Motion m, bool odometry) {
  test::RunConfig c;
  c.motion = m;
  c.odometry = odometry;
  c.imu = odometry;
  return c;
}

// Measured figures (seed 1, 6 s, predictions from 1 s at 60 Hz, 50 ms ahead, vision 40 ms late):
//   vision only  lateral 0.5 m/s median 2.08 p95 4.27 mm; turning 20 deg/s median 2.09 p95 4.21;
//                stop-and-go median 2.62 p95 11.4 max 14.5 mm
//   odometry     lateral 0.5 m/s median 0.93 p95 1.52 mm; 0.25 m/s median 0.70; turning 20 deg/s
//                median 0.60 p95 1.10; stop-and-go median 0.90 p95 2.24 mm
// Bounds are about 3x those.
TEST(PosePredictor, VisionOnlyFollowsKnownMotions) {
  const Figures lateral = figures(config(test::Motion::lateral, false), "lateral 0.5 vision");
  EXPECT_LT(lateral.median_mm, 6.3);
  EXPECT_LT(lateral.p95_mm, 13.0);
  EXPECT_EQ(lateral.vision, 301);
  EXPECT_EQ(lateral.unusable, 0);
  const Figures turning = figures(config(test::Motion::turning, false), "turning 20 vision");
  EXPECT_LT(turning.median_mm, 6.3);
  const Figures stop_go = figures(config(test::Motion::stop_and_go, false), "stop-and-go vision");
  EXPECT_LT(stop_go.median_mm, 8.0);
  EXPECT_LT(stop_go.p95_mm, 34.0);
}

TEST(PosePredictor, OdometryFusedFollowsKnownMotions) {
  const Figures lateral = figures(config(test::Motion::lateral, true), "lateral 0.5 odometry");
  EXPECT_LT(lateral.median_mm, 2.8);
  EXPECT_LT(lateral.p95_mm, 4.6);
  EXPECT_EQ(lateral.odometry, 301);  // every prediction from the odometry path
  auto slow = config(test::Motion::lateral, true);
  slow.speed_mps = 0.25;
  EXPECT_LT(figures(slow, "lateral 0.25 odometry").median_mm, 2.1);
  const Figures turning = figures(config(test::Motion::turning, true), "turning 20 odometry");
  EXPECT_LT(turning.median_mm, 1.8);
  EXPECT_LT(turning.p95_mm, 3.3);
  // The rotation matters while turning: the optical axis' point 1 m ahead, measured 1.13 mm (with
  // the pairing at delivery instead of the stamp: 13.3 mm).
  EXPECT_LT(turning.axis_median_mm, 3.4);
  EXPECT_EQ(turning.odometry, 301);
}

TEST(PosePredictor, OdometryBeatsVisionOnlyOnStopAndGo) {
  const Figures vision = figures(config(test::Motion::stop_and_go, false), "stop-and-go vision");
  const Figures odometry = figures(config(test::Motion::stop_and_go, true), "stop-and-go odometry");
  EXPECT_LT(odometry.median_mm, 2.7);
  EXPECT_LT(odometry.p95_mm, 6.7);
  EXPECT_LT(odometry.max_mm, 8.1);  // measured 2.71
  // Measured 0.90 vs 2.62 mm (p95 2.24 vs 11.4): the odometry path extrapolates 50 ms past an
  // on-time measurement, vision alone 90 ms past a late one through the accelerations.
  EXPECT_LT(odometry.p95_mm, 0.5 * vision.p95_mm);
  EXPECT_LT(odometry.median_mm, 0.5 * vision.median_mm);
}

TEST(PosePredictor, LongerDelayAndHorizonStayWithinBounds) {
  auto c = config(test::Motion::lateral, true);
  c.vision_delay_s = 0.05;
  c.horizon_s = 0.06;
  const Figures f = figures(c, "lateral 0.5 odometry 50+60 ms");
  EXPECT_LT(f.median_mm, 3.0);  // measured 0.97
  EXPECT_EQ(f.odometry, 301);
  c.odometry = c.imu = false;
  c.vision_delay_s = 0.03;
  c.horizon_s = 0.04;
  const Figures v = figures(c, "lateral 0.5 vision 30+40 ms");
  EXPECT_EQ(v.vision, 301);
  EXPECT_LT(v.median_mm, 5.2);  // measured 1.71
}

// The vision-only model on the motion it assumes (white acceleration, the settings' noise): the mean
// 6-dof NEES of 301 predictions is near 6. Consecutive predictions are correlated, so the band is
// wider than the chi-square band of 301 independent draws ([5.6, 6.4]). Measured 6.41.
TEST(PosePredictor, VisionOnlyCovarianceIsConsistent) {
  auto c = config(test::Motion::random, false);
  c.identity_extrinsics = true;
  PredictorSettings s = run_settings();
  s.accel_noise_mps2 = c.random_accel_mps2;
  s.angular_accel_noise_deg_s2 = c.random_angular_deg_s2;
  const test::RunResult r = test::run(c, s);
  ASSERT_EQ(r.nees.size(), 301u);
  const double m = test::mean(r.nees);
  std::printf("random motion, vision only: mean NEES %.2f over %zu predictions\n", m, r.nees.size());
  EXPECT_GT(m, 4.0);
  EXPECT_LT(m, 9.0);
  // The odometry path's covariance is conservative on the known motions (drift and extrapolation
  // noise cover more than the simulated odometry does): mean NEES measured 0.97; it must not be
  // over-confident.
  const test::RunResult o = test::run(config(test::Motion::lateral, true), run_settings());
  EXPECT_LT(test::mean(o.nees), 6.0);
}

}  // namespace
}  // namespace mpar::pose_prediction
