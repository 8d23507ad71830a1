// SPDX-License-Identifier: Apache-2.0
// Photon-time scoring on hand-built input: a projector moving at a known constant velocity or
// turning at a known rate over a shown interval, content made for a known pose of that interval.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <mpar/projection_evaluator/photon_evaluator.hpp>

#include "test_scenes.hpp"

using namespace mpar;
using namespace mpar::projection_evaluator;

namespace {

constexpr double kDistance_m = 1.2;
constexpr double kInterval_s = 1.0 / 60.0;
constexpr double kSpeed_mps = 0.5;

using Motion = std::function<Eigen::Isometry3d(double t_s)>;

// Frontal projector at kDistance_m moving along world x at `speed_mps`, at x = 0 at t = 0.
Motion lateral(double speed_mps) {
  return [speed_mps](double t_s) {
    Eigen::Isometry3d T = test::frontal(kDistance_m);
    T.translation().x() += speed_mps * t_s;
    return T;
  };
}

// Frontal projector turning about its own vertical axis (world y) at `rate_dps`, frontal at t = 0.
Motion turning(double rate_dps) {
  return [rate_dps](double t_s) {
    Eigen::Isometry3d T = test::frontal(kDistance_m);
    T.linear() =
        Eigen::AngleAxisd(rate_dps * M_PI / 180.0 * t_s, Eigen::Vector3d::UnitY()).toRotationMatrix() * T.linear();
    return T;
  };
}

// Shown over [from, from + kInterval_s] with `samples` evenly spaced true poses.
ShownFrame shown(std::int64_t stamp_ns, double from_s, const Motion& motion, const std::string& phase = "lateral",
                 int samples = 9) {
  ShownFrame f;
  f.stamp_ns = stamp_ns;
  f.shown_from_s = from_s;
  f.shown_until_s = from_s + kInterval_s;
  f.phase = phase;
  f.K_true = test::projector_intrinsics();
  for (int i = 0; i < samples; ++i) {
    const double t = from_s + kInterval_s * i / (samples - 1);
    f.sample_times_s.push_back(t);
    f.T_world_projector_true.push_back(motion(t));
  }
  return f;
}

FrameTiming made_for(std::int64_t stamp_ns, const Eigen::Isometry3d& T_used,
                     PredictionSource source = PredictionSource::odometry, double horizon_s = 0.05) {
  FrameTiming t;
  t.stamp_ns = stamp_ns;
  t.T_world_projector_used = T_used;
  t.source = source;
  t.prediction_horizon_s = horizon_s;
  return t;
}

// The corners of a 0.4 m x 0.2 m item and its centre, on the wall.
std::vector<Eigen::Vector3d> item() {
  return {{-0.2, -0.1, 0.0}, {0.2, -0.1, 0.0}, {0.2, 0.1, 0.0}, {-0.2, 0.1, 0.0}, {0.0, 0.0, 0.0}};
}

const std::vector<double> kRates_hz{60.0, 120.0, 240.0};

PhotonFrameResult score(const ShownFrame& s, const FrameTiming& t, const sim_rig::RayCaster& scene,
                        const std::vector<Eigen::Vector3d>& planned = item()) {
  return evaluate_shown_frame(scene, test::projector_intrinsics(), planned, {s, t}, kRates_hz);
}

}  // namespace

TEST(PhotonEvaluation, ContentForTheMidIntervalPoseHasNoMeanErrorAndSmearsOverTheInterval) {
  const auto scene = test::wall();
  const Motion m = lateral(kSpeed_mps);
  const ShownFrame s = shown(1, 0.1, m);  // the projector 5 cm right of the item's centre
  const PhotonFrameResult r = score(s, made_for(1, m(0.1 + kInterval_s / 2)), scene);
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.detail;
  ASSERT_EQ(r.points.size(), 5u);
  const double smear_m = kSpeed_mps * kInterval_s;  // 8.333 mm
  for (const auto& p : r.points) {
    EXPECT_LT(p.error_m, 1e-9);
    EXPECT_NEAR(p.smear_m, smear_m, 1e-6 * smear_m);
  }
  EXPECT_LT(r.median_m, 1e-9);
  EXPECT_NEAR(r.smear_median_m, smear_m, 1e-6 * smear_m);
  EXPECT_NEAR(r.speed_mps, kSpeed_mps, 1e-9);
  EXPECT_NEAR(r.angular_rate_dps, 0.0, 1e-6);
  // The physical minimum: the sweep in one refresh period at the true motion.
  ASSERT_EQ(r.min_smear_m.size(), 3u);
  EXPECT_NEAR(r.min_smear_m[0], kSpeed_mps / 60.0, 1e-6 * smear_m);
  EXPECT_NEAR(r.min_smear_m[1], kSpeed_mps / 120.0, 1e-6 * smear_m);
  EXPECT_NEAR(r.min_smear_m[2], kSpeed_mps / 240.0, 1e-6 * smear_m);
}

TEST(PhotonEvaluation, ContentForTheStartOfTheIntervalLagsByHalfTheSweep) {
  const auto scene = test::wall();
  const Motion m = lateral(kSpeed_mps);
  const PhotonFrameResult r = score(shown(1, 0.1, m), made_for(1, m(0.1)), scene);
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.detail;
  const double lag_m = kSpeed_mps * kInterval_s / 2;  // 4.167 mm
  for (const auto& p : r.points) {
    EXPECT_NEAR(p.error_m, lag_m, 1e-6 * lag_m);
    // Content drawn where the rig was lands ahead of the plan in the direction of motion.
    EXPECT_NEAR(p.mean_landed_world_m.x() - p.planned_world_m.x(), lag_m, 1e-6 * lag_m);
  }
  EXPECT_NEAR(r.median_m, lag_m, 1e-6 * lag_m);
  EXPECT_NEAR(r.p95_m, lag_m, 1e-6 * lag_m);
  // The same smear, whatever pose the content was made for.
  EXPECT_NEAR(r.smear_median_m, 2 * lag_m, 2e-6 * lag_m);
  // A frame shown for two refreshes smears twice as far, its minimum for 60 Hz does not change.
  ShownFrame twice = shown(2, 0.1, m);
  for (std::size_t i = 0; i < twice.sample_times_s.size(); ++i) {
    twice.sample_times_s[i] = 0.1 + 2 * kInterval_s * static_cast<double>(i) / 8.0;
    twice.T_world_projector_true[i] = m(twice.sample_times_s[i]);
  }
  twice.shown_until_s = 0.1 + 2 * kInterval_s;
  const PhotonFrameResult r2 = score(twice, made_for(2, m(0.1 + kInterval_s)), scene);
  ASSERT_EQ(r2.outcome.code, Code::ok);
  EXPECT_LT(r2.median_m, 1e-9);  // made for the middle of its two refreshes
  EXPECT_NEAR(r2.smear_median_m, 4 * lag_m, 4e-6 * lag_m);
  EXPECT_NEAR(r2.min_smear_m[0], kSpeed_mps / 60.0, 1e-6 * lag_m);
}

TEST(PhotonEvaluation, TurningProjectorSweepsTheCentreByTheTangent) {
  const auto scene = test::wall();
  constexpr double kRate_dps = 20.0;
  const Motion m = turning(kRate_dps);
  // Shown over [-T/2, T/2]: made for the pose of t = 0 (mid-interval).
  const PhotonFrameResult r = score(shown(1, -kInterval_s / 2, m, "turn"), made_for(1, m(0.0)), scene);
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.detail;
  ASSERT_EQ(r.points.size(), 5u);
  const PhotonPointError& centre = r.points.back();
  ASSERT_NEAR(centre.planned_world_m.norm(), 0.0, 1e-12);
  // The centre is lit at x = -D tan(w t): symmetric about 0 over the interval, swept monotonically.
  const double half_angle_rad = kRate_dps * M_PI / 180.0 * kInterval_s / 2;
  const double sweep_m = 2 * kDistance_m * std::tan(half_angle_rad);  // 6.981 mm
  EXPECT_LT(centre.error_m, 1e-9);
  EXPECT_NEAR(centre.smear_m, sweep_m, 1e-6 * sweep_m);
  EXPECT_NEAR(r.angular_rate_dps, kRate_dps, 1e-6 * kRate_dps);
  EXPECT_NEAR(r.speed_mps, 0.0, 1e-12);
  // Off the axis the tangent is not linear in the angle: the corners average off the plan by a
  // little (second order), and sweep farther than the centre.
  for (std::size_t i = 0; i + 1 < r.points.size(); ++i) {
    EXPECT_LT(r.points[i].error_m, 1e-5);
    EXPECT_GT(r.points[i].smear_m, sweep_m);
  }
}

TEST(PhotonEvaluation, PointsOffTheSceneOutsideTheImageOrHiddenAreNotCounted) {
  // A 1 m x 1 m wall: the estimate 0.2 m to the left draws (0.45, 0, 0) where the true
  // projector lights x = 0.65, beyond the wall's edge.
  sim_rig::SceneDescription d;
  sim_rig::PlaneItem p;
  p.name = "small_wall";
  p.size_m = Eigen::Vector2d(1.0, 1.0);
  d.planes.push_back(p);
  const Eigen::Vector3d occluder(0.05, 0.0, 0.6);  // on the ray from the projector to (0.1, 0, 0)
  sim_rig::BoxItem b;
  b.name = "occluder";
  b.centre_m = occluder;
  b.size_m = Eigen::Vector3d(0.05, 0.05, 0.05);
  d.boxes.push_back(b);
  const sim_rig::RayCaster scene(d);
  const Motion m = lateral(0.0);
  Eigen::Isometry3d T_used = m(0.0);
  T_used.translation().x() -= 0.2;
  // Counted: (-0.3, 0, 0). Off the scene: (0.45, 0, 0). Outside the image: (-1.9, 0, 0). Hidden: (0.1, 0, 0).
  const std::vector<Eigen::Vector3d> planned{{-0.3, 0.0, 0.0}, {0.45, 0.0, 0.0}, {-1.9, 0.0, 0.0}, {0.1, 0.0, 0.0}};
  const PhotonFrameResult r = score(shown(1, 0.0, m), made_for(1, T_used), scene, planned);
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.detail;
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_NEAR(r.points[0].planned_world_m.x(), -0.3, 1e-12);
  EXPECT_NEAR(r.points[0].error_m, 0.2, 1e-9);
  // Nothing counts: the outcome says so and the figures are NaN.
  const PhotonFrameResult none = score(shown(2, 0.0, m), made_for(2, T_used), scene, {planned[1], planned[2]});
  EXPECT_EQ(none.outcome.code, Code::insufficient_data);
  EXPECT_TRUE(none.points.empty());
  EXPECT_TRUE(std::isnan(none.median_m));
}

TEST(PhotonEvaluation, DarkFramesAndBadSamples) {
  const auto scene = test::wall();
  const Motion m = lateral(kSpeed_mps);
  FrameTiming dark = made_for(1, m(0.0));
  dark.content = false;
  const PhotonFrameResult r = score(shown(1, 0.0, m), dark, scene);
  EXPECT_EQ(r.outcome.code, Code::insufficient_data);
  EXPECT_FALSE(r.content);
  EXPECT_TRUE(r.points.empty());
  EXPECT_NEAR(r.speed_mps, kSpeed_mps, 1e-9);  // the motion is known without content
  ShownFrame one = shown(2, 0.0, m, "lateral", 2);
  one.sample_times_s.pop_back();
  EXPECT_EQ(score(one, made_for(2, m(0.0)), scene).outcome.code, Code::invalid_input);
  ShownFrame backwards = shown(3, 0.0, m);
  std::swap(backwards.sample_times_s[2], backwards.sample_times_s[3]);
  EXPECT_EQ(score(backwards, made_for(3, m(0.0)), scene).outcome.code, Code::invalid_input);
}

TEST(PhotonMatcher, PairsByStampOnlyInEitherOrderWithinItsBound) {
  const Motion m = lateral(kSpeed_mps);
  PhotonMatcher matcher(3);
  matcher.add_shown(shown(100, 0.0, m));
  matcher.add_timing(made_for(101, m(0.0)));  // a different stamp: never pairs with 100
  EXPECT_TRUE(matcher.take_ready().empty());
  EXPECT_EQ(matcher.waiting_shown(), 1u);
  EXPECT_EQ(matcher.waiting_timing(), 1u);
  matcher.add_timing(made_for(100, m(0.0)));
  matcher.add_shown(shown(101, 0.1, m));
  const auto ready = matcher.take_ready();
  ASSERT_EQ(ready.size(), 2u);
  EXPECT_EQ(ready[0].shown.stamp_ns, 100);
  EXPECT_EQ(ready[0].timing.stamp_ns, 100);
  EXPECT_EQ(ready[1].shown.stamp_ns, 101);
  EXPECT_EQ(ready[1].timing.stamp_ns, 101);
  // Timings of frames never shown: the oldest go once the bound is passed.
  for (std::int64_t stamp = 200; stamp < 205; ++stamp) matcher.add_timing(made_for(stamp, m(0.0)));
  EXPECT_TRUE(matcher.take_ready().empty());
  EXPECT_EQ(matcher.waiting_timing(), 3u);
  EXPECT_EQ(matcher.dropped(), 2u);
  matcher.add_shown(shown(200, 0.2, m));  // dropped already
  matcher.add_shown(shown(204, 0.3, m));
  const auto late = matcher.take_ready();
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].shown.stamp_ns, 204);
}

TEST(PhotonEvaluator, TablePerPhaseWithStopsAndOvershoot) {
  PhotonEvaluator e(PhotonSettings{}, test::wall(), item());
  // Moving at 0.5 m/s for 10 frames, content made for the start of each interval (4.17 mm lag);
  // then stopped: frame medians 3, 1, 1 mm within 0.5 s of the stop, and 6 mm after the window.
  const Motion go = lateral(kSpeed_mps);
  std::int64_t stamp = 1000;
  for (int k = 0; k < 10; ++k, ++stamp) {
    const double from = k * kInterval_s;
    e.add_shown(shown(stamp, from, go, "go"));
    e.add_timing(made_for(stamp, go(from), PredictionSource::odometry, 0.040));
  }
  const double stop_x = kSpeed_mps * 10 * kInterval_s;
  const Motion rest = [&](double) {
    Eigen::Isometry3d T = test::frontal(kDistance_m);
    T.translation().x() = stop_x;
    return T;
  };
  const std::vector<std::pair<double, double>> stopped{{0.0, 0.003}, {0.1, 0.001}, {0.3, 0.001}, {0.6, 0.006}};
  for (const auto& [after_s, error_m] : stopped) {
    Eigen::Isometry3d T_used = rest(0.0);
    T_used.translation().x() -= error_m;
    const double from = 10 * kInterval_s + after_s;
    e.add_shown(shown(stamp, from, rest, "stop"));
    e.add_timing(made_for(stamp, T_used, PredictionSource::vision, 0.020));
    ++stamp;
  }
  FrameTiming dark = made_for(stamp, rest(0.0));
  dark.content = false;
  e.add_shown(shown(stamp, 10 * kInterval_s + 0.7, rest, "stop"));
  e.add_timing(dark);
  // Results wait for the given calibration.
  EXPECT_TRUE(e.evaluate_ready().empty());
  e.set_given_intrinsics(test::projector_intrinsics());
  EXPECT_EQ(e.evaluate_ready().size(), 15u);
  EXPECT_EQ(e.frames_scored(), 15u);

  const auto rows = e.rows();
  ASSERT_EQ(rows.size(), 3u);
  const double lag_m = kSpeed_mps * kInterval_s / 2;
  const PhotonRow& go_row = rows[0];
  EXPECT_EQ(go_row.phase, "go");
  EXPECT_EQ(go_row.frames, 10u);
  EXPECT_EQ(go_row.content_frames, 10u);
  EXPECT_EQ(go_row.points, 50u);
  EXPECT_NEAR(go_row.median_m, lag_m, 1e-6 * lag_m);
  EXPECT_NEAR(go_row.p95_m, lag_m, 1e-6 * lag_m);
  EXPECT_NEAR(go_row.smear_median_m, 2 * lag_m, 2e-6 * lag_m);
  ASSERT_EQ(go_row.min_smear_m.size(), 3u);
  EXPECT_NEAR(go_row.min_smear_m[0], kSpeed_mps / 60, 1e-6 * lag_m);
  EXPECT_NEAR(go_row.min_smear_m[1], kSpeed_mps / 120, 1e-6 * lag_m);
  EXPECT_NEAR(go_row.min_smear_m[2], kSpeed_mps / 240, 1e-6 * lag_m);
  EXPECT_NEAR(go_row.speed_median_mps, kSpeed_mps, 1e-9);
  EXPECT_NEAR(go_row.horizon_median_s, 0.040, 1e-12);
  EXPECT_EQ(go_row.source, "odometry");
  EXPECT_EQ(go_row.stops, 0u);
  EXPECT_TRUE(std::isnan(go_row.overshoot_m));

  const PhotonRow& stop_row = rows[1];
  EXPECT_EQ(stop_row.phase, "stop");
  EXPECT_EQ(stop_row.frames, 5u);
  EXPECT_EQ(stop_row.content_frames, 4u);
  EXPECT_EQ(stop_row.measured_frames, 4u);
  EXPECT_NEAR(stop_row.median_m, 0.002, 1e-9);  // 5 x 1, 5 x 1, 5 x 3, 5 x 6 mm: between ranks 10 and 11
  EXPECT_NEAR(stop_row.smear_median_m, 0.0, 1e-9);
  EXPECT_NEAR(stop_row.min_smear_m[0], 0.0, 1e-9);
  EXPECT_EQ(stop_row.source, "vision");
  EXPECT_EQ(stop_row.stops, 1u);
  EXPECT_NEAR(stop_row.overshoot_m, 0.003, 1e-9);  // the 6 mm frame is 0.6 s after the stop

  const PhotonRow& all = rows[2];
  EXPECT_EQ(all.phase, "all");
  EXPECT_EQ(all.frames, 15u);
  EXPECT_EQ(all.content_frames, 14u);
  EXPECT_EQ(all.points, 70u);
  EXPECT_EQ(all.stops, 1u);
  EXPECT_NEAR(all.overshoot_m, 0.003, 1e-9);

  const std::string report = e.report();
  EXPECT_NE(report.find("min60Hz_mm"), std::string::npos) << report;
  const std::string csv = e.frames_csv();
  EXPECT_EQ(
      csv.rfind("stamp_s,phase,content,speed_mps,angular_rate_dps,source,horizon_ms,median_mm,p95_mm,smear_mm\n", 0),
      0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 16);
  EXPECT_NE(csv.find("\n0.000001000,go,1,0.5,"), std::string::npos) << csv;
}

TEST(PhotonEvaluator, SettingsAreRefusedWithTheRule) {
  EXPECT_NO_THROW(PhotonSettings{}.validate());
  PhotonSettings s;
  s.refresh_rates_hz.clear();
  s.overshoot_window_s = 0.0;
  const auto v = s.violations("photon_");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].rfind("photon_overshoot_window_s", 0), 0u) << v[0];
  EXPECT_EQ(v[1].rfind("photon_refresh_rates_hz", 0), 0u) << v[1];
  EXPECT_THROW(PhotonEvaluator(s, test::wall(), item()), std::invalid_argument);
}
