// SPDX-License-Identifier: Apache-2.0
// Bad input and the fallbacks: each rejected with its code and counted; odometry that stops, jumps
// or runs on another clock hands over to vision only; the horizon and vision-age bounds; reset.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mpar/pose_prediction/pose_predictor.hpp"

namespace mpar::pose_prediction {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A base moving at 0.5 m/s along world x (camera = base), exact odometry from an offset origin
/// (100 Hz, on time), exact vision every 33 ms delivered 40 ms late; a 1 ms clock.
struct Feeder {
  PosePredictor predictor{PredictorSettings{}};
  long now_ms = 0;
  bool vision = true;
  bool odometry = true;
  Eigen::Isometry3d T_odom_world =
      Eigen::Isometry3d(Eigen::Translation3d(0.4, -0.1, 0.0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));

  static Eigen::Isometry3d truth(double t) { return Eigen::Isometry3d(Eigen::Translation3d(0.5 * t, 0.0, 1.0)); }
  double now() const { return static_cast<double>(now_ms) * 1e-3; }

  OdometrySample odometry_at(double t) const {
    OdometrySample o;
    o.stamp_s = t;
    o.T_odom_base = T_odom_world * truth(t);
    o.linear_base_mps = Eigen::Vector3d(0.5, 0.0, 0.0);
    return o;
  }

  void advance_to(double t_s) {
    const long end = std::lround(t_s * 1e3);
    for (++now_ms; now_ms <= end; ++now_ms) {
      if (odometry && now_ms % 10 == 0) {
        EXPECT_TRUE(predictor.add_odometry(odometry_at(now()), now()).ok());
      }
      const long stamp = now_ms - 40;
      if (vision && stamp >= 0 && stamp % 33 == 0) {
        VisionSample v;
        v.stamp_s = static_cast<double>(stamp) * 1e-3;
        v.T_world_camera = truth(v.stamp_s);
        EXPECT_TRUE(predictor.add_vision(v, now()).ok());
      }
    }
    now_ms = end;
  }

  Prediction predict_ahead(double ahead_s) const { return predictor.predict(now() + ahead_s, now()); }
  double error_mm(const Prediction& p, double ahead_s) const {
    return 1e3 * (p.T_world_camera.translation() - truth(now() + ahead_s).translation()).norm();
  }
};

TEST(PredictorInputs, NotInitialisedUntilVisionAndAfterReset) {
  Feeder f;
  EXPECT_EQ(f.predict_ahead(0.05).outcome.code, Code::not_initialised);
  f.advance_to(1.0);
  const Prediction p = f.predict_ahead(0.05);
  ASSERT_EQ(p.outcome.code, Code::ok) << p.outcome.to_string();
  EXPECT_EQ(p.source, PredictionSource::odometry);
  // Exact inputs: measured 1e-10 mm. The vision poses arrive 40 ms late, after newer odometry; paired
  // with the odometry at delivery instead of at their stamp they would be 20 mm off.
  EXPECT_LT(f.error_mm(p, 0.05), 0.01);
  EXPECT_NEAR(p.horizon_s, 0.05, 1e-9);  // from the newest odometry, at t_now
  f.predictor.reset();
  EXPECT_EQ(f.predict_ahead(0.05).outcome.code, Code::not_initialised);
  EXPECT_EQ(f.predictor.status().resets, 1u);
  EXPECT_FALSE(f.predictor.status().odometry_anchored);
}

TEST(PredictorInputs, VisionOnlyWithoutOdometryIsOk) {
  Feeder f;
  f.odometry = false;
  f.advance_to(1.0);
  const Prediction p = f.predict_ahead(0.05);
  ASSERT_EQ(p.outcome.code, Code::ok) << p.outcome.to_string();
  EXPECT_EQ(p.source, PredictionSource::vision);
  EXPECT_LT(f.error_mm(p, 0.05), 0.05);  // constant velocity, exact vision: measured < 1e-3 mm
  EXPECT_GT(p.horizon_s, 0.09);          // 40 ms late + up to 33 ms + 50 ms ahead
}

TEST(PredictorInputs, OdometryThatStopsFallsBackToVision) {
  Feeder f;
  f.advance_to(1.0);
  f.odometry = false;
  f.advance_to(1.2);  // newest odometry 0.2 s old > odometry_timeout_s 0.1
  const Prediction p = f.predict_ahead(0.05);
  EXPECT_EQ(p.outcome.code, Code::degraded) << p.outcome.to_string();
  EXPECT_EQ(p.source, PredictionSource::vision);
  EXPECT_EQ(f.predictor.status().mode, PredictionSource::vision);
  EXPECT_LT(f.error_mm(p, 0.05), 0.05);
  f.odometry = true;  // resumes: a gap, the same frame, no jump; answers from odometry again
  f.advance_to(1.5);
  EXPECT_EQ(f.predict_ahead(0.05).source, PredictionSource::odometry);
  EXPECT_EQ(f.predictor.status().odometry_jumps, 0u);
}

TEST(PredictorInputs, OdometryJumpIsFlaggedAndReanchored) {
  Feeder f;
  f.advance_to(1.0);
  // Odometry relocalises by 0.2 m: the sample is a jump, the fusion waits for a vision pose.
  f.T_odom_world.translation() += Eigen::Vector3d(0.2, 0.0, 0.0);
  f.odometry = false;
  f.now_ms += 10;
  const Outcome jump = f.predictor.add_odometry(f.odometry_at(f.now()), f.now());
  EXPECT_EQ(jump.code, Code::quality_gate);
  EXPECT_EQ(f.predictor.status().odometry_jumps, 1u);
  EXPECT_EQ(f.predictor.status().last_error.code, Code::quality_gate);
  EXPECT_FALSE(f.predictor.status().odometry_anchored);
  Prediction p = f.predict_ahead(0.05);
  EXPECT_EQ(p.outcome.code, Code::degraded);
  EXPECT_EQ(p.source, PredictionSource::vision);
  // Consistent odometry in the new frame and the next vision poses re-anchor it.
  f.odometry = true;
  f.advance_to(1.2);
  p = f.predict_ahead(0.05);
  EXPECT_EQ(p.outcome.code, Code::ok) << p.outcome.to_string();
  EXPECT_EQ(p.source, PredictionSource::odometry);
  EXPECT_LT(f.error_mm(p, 0.05), 0.01);
  EXPECT_EQ(f.predictor.status().anchors, 2u);
}

TEST(PredictorInputs, OdometryOnAnotherClockIsRefused) {
  Feeder f;
  f.advance_to(1.0);
  OdometrySample o = f.odometry_at(f.now() + 0.01);
  o.stamp_s += 100.0;  // e.g. wall clock against sim time
  EXPECT_EQ(f.predictor.add_odometry(o, f.now()).code, Code::stale);
  EXPECT_EQ(f.predictor.add_odometry(o).code, Code::stale);  // without t_now: against the last vision stamp
  EXPECT_EQ(f.predictor.status().odometry_rejected_clock, 2u);
  EXPECT_EQ(f.predict_ahead(0.05).source, PredictionSource::odometry);  // the good stream still answers
}

TEST(PredictorInputs, OdometryAllOnAnotherClockLeavesVisionOnlyDegraded) {
  Feeder f;
  f.odometry = false;
  for (int i = 0; i < 100; ++i) {
    OdometrySample o = f.odometry_at(0.01 * i);
    o.stamp_s += 1.7e9;  // a wall clock against sim time
    f.now_ms = 10 * i;
    EXPECT_EQ(f.predictor.add_odometry(o, f.now()).code, Code::stale);
  }
  f.now_ms = 0;
  f.advance_to(1.0);
  const Prediction p = f.predict_ahead(0.05);
  EXPECT_EQ(p.source, PredictionSource::vision);
  EXPECT_EQ(p.outcome.code, Code::degraded);  // not ok: odometry is offered but unusable
  EXPECT_EQ(f.predictor.status().odometry_rejected_clock, 100u);
  f.predictor.reset();
  f.advance_to(1.2);
  EXPECT_EQ(f.predict_ahead(0.05).outcome.code, Code::ok);  // after reset: never offered, vision alone is ok
}

TEST(PredictorInputs, NonFiniteAndNonRigidInputIsInvalid) {
  Feeder f;
  f.advance_to(1.0);
  VisionSample v;
  v.stamp_s = 2.0;
  v.T_world_camera.translation().x() = kNaN;
  EXPECT_EQ(f.predictor.add_vision(v).code, Code::invalid_input);
  v.T_world_camera = Eigen::Isometry3d::Identity();
  v.T_world_camera.linear() *= 1.1;  // not a rotation
  EXPECT_EQ(f.predictor.add_vision(v).code, Code::invalid_input);
  v.T_world_camera = Eigen::Isometry3d::Identity();
  v.covariance = -Matrix6d::Identity();  // not positive definite
  EXPECT_EQ(f.predictor.add_vision(v).code, Code::invalid_input);
  EXPECT_EQ(f.predictor.status().vision_rejected_invalid, 3u);

  OdometrySample o = f.odometry_at(f.now() + 0.001);
  o.linear_base_mps.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(f.predictor.add_odometry(o, f.now()).code, Code::invalid_input);
  o = f.odometry_at(f.now() + 0.001);
  o.T_odom_base.linear() *= -1.0;  // det -1
  EXPECT_EQ(f.predictor.add_odometry(o, f.now()).code, Code::invalid_input);
  EXPECT_EQ(f.predictor.status().odometry_rejected_invalid, 2u);

  ImuSample u;
  u.stamp_s = kNaN;
  EXPECT_EQ(f.predictor.add_imu(u, f.now()).code, Code::invalid_input);
  EXPECT_EQ(f.predictor.status().imu_rejected_invalid, 1u);
  EXPECT_EQ(f.predict_ahead(0.05).outcome.code, Code::ok);
  EXPECT_EQ(f.predict_ahead(kNaN).outcome.code, Code::invalid_input);
}

TEST(PredictorInputs, StampsGoingBackwardsAreRefused) {
  Feeder f;
  f.advance_to(1.0);
  VisionSample v;
  v.stamp_s = 0.5;  // older than the last vision pose
  v.T_world_camera = Feeder::truth(0.5);
  EXPECT_EQ(f.predictor.add_vision(v, f.now()).code, Code::stale);
  EXPECT_EQ(f.predictor.add_odometry(f.odometry_at(f.now()), f.now()).code, Code::stale);  // the same stamp again
  ImuSample u;
  u.stamp_s = f.now();
  EXPECT_TRUE(f.predictor.add_imu(u, f.now()).ok());
  u.stamp_s -= 0.01;
  EXPECT_EQ(f.predictor.add_imu(u, f.now()).code, Code::stale);
  const PredictorStatus s = f.predictor.status();
  EXPECT_EQ(s.vision_rejected_order, 1u);
  EXPECT_EQ(s.odometry_rejected_order, 1u);
  EXPECT_EQ(s.imu_rejected_order, 1u);
}

TEST(PredictorInputs, SaturatedImuIsNotUsed) {
  Feeder f;
  f.advance_to(1.0);
  ImuSample u;
  u.stamp_s = f.now();
  u.angular_base_rps = Eigen::Vector3d(0.0, 0.0, 10.0);  // 573 deg/s >= gyro_saturation_deg_s 500
  EXPECT_EQ(f.predictor.add_imu(u, f.now()).code, Code::quality_gate);
  u.stamp_s += 0.005;
  u.angular_base_rps.setZero();
  u.linear_accel_base_mps2 = Eigen::Vector3d(200.0, 0.0, 9.81);  // beyond 156 m/s^2
  EXPECT_EQ(f.predictor.add_imu(u, f.now()).code, Code::quality_gate);
  EXPECT_EQ(f.predictor.status().imu_saturated, 2u);
  // The extrapolation uses odometry's rate, not the saturated one: still exact.
  const Prediction p = f.predict_ahead(0.05);
  EXPECT_EQ(p.source, PredictionSource::odometry);
  EXPECT_LT(f.error_mm(p, 0.05), 0.01);
}

TEST(PredictorInputs, NeverExtrapolatesBeyondTheHorizon) {
  Feeder f;
  f.advance_to(1.0);
  EXPECT_EQ(f.predict_ahead(0.14).outcome.code, Code::ok);
  const Prediction far = f.predict_ahead(0.2);  // odometry horizon 0.2 s > 0.15; vision's longer still
  EXPECT_EQ(far.outcome.code, Code::stale);
  EXPECT_EQ(far.source, PredictionSource::none);
  // Vision alone: the horizon counts from the last vision stamp (40-73 ms old).
  f.odometry = false;
  f.advance_to(1.2);
  EXPECT_EQ(f.predict_ahead(0.05).outcome.code, Code::degraded);
  EXPECT_EQ(f.predict_ahead(0.12).outcome.code, Code::stale);
  // No vision for longer than max_vision_age_s: stale, whatever odometry says.
  f.odometry = true;
  f.vision = false;
  f.advance_to(1.8);
  EXPECT_EQ(f.predict_ahead(0.0).outcome.code, Code::stale);
}

TEST(PredictorInputs, ProjectorPoseIsTheCameraPoseTimesTheExtrinsic) {
  Feeder f;
  f.advance_to(1.0);
  const Eigen::Isometry3d T_camera_projector(Eigen::Translation3d(0.1, 0.0, 0.0));
  const Prediction c = f.predict_ahead(0.05);
  const Prediction p = f.predictor.predict_projector(f.now() + 0.05, f.now(), T_camera_projector);
  ASSERT_EQ(p.outcome.code, Code::ok);
  EXPECT_LT((p.T_world_camera.matrix() - (c.T_world_camera * T_camera_projector).matrix()).norm(), 1e-12);
  EXPECT_GE(p.covariance(3, 3), 0.0);
}

}  // namespace
}  // namespace mpar::pose_prediction
