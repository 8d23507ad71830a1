// SPDX-License-Identifier: Apache-2.0
// Simulated odometry and IMU of the robot base (motion_sensors.hpp): exact with zero errors, drift
// as configured, specific force and saturation, determinism, refusals, the README tables.
#include <mpar/sim_rig/motion_sensors.hpp>
#include <mpar/testing/readme_parameters.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace mpar::sim_rig {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

OdometryModelSettings perfect_odometry() {
  OdometryModelSettings o;
  o.linear_noise_mps = 0.0;
  o.angular_noise_deg_s = 0.0;
  o.scale_error = 0.0;
  o.yaw_drift_deg_s = 0.0;
  return o;
}

ImuModelSettings perfect_imu() {
  ImuModelSettings i;
  i.gyro_noise_deg_s = 0.0;
  i.accel_noise_mps2 = 0.0;
  i.gyro_bias_deg_s = 0.0;
  i.accel_bias_mps2 = 0.0;
  return i;
}

RigDescription motion_rig() { return load_rig(test::params_file("sim_rig_motion.yaml")); }

// The first segment only (lateral at 0.25 m/s, 8.2 s) or one drive away from the start.
TrajectorySettings one_segment(const RigDescription& rig, std::size_t index) {
  TrajectorySettings t = rig.trajectory;
  t.motion.segments = {rig.trajectory.motion.segments[index]};
  return t;
}

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

// The true T_odom_base at t.
Eigen::Isometry3d true_odom_base(const MotionSensorModel& model, const Trajectory& traj, double t_s) {
  return model.T_world_odom().inverse() * traj.T_world_anchor(t_s);
}

TEST(MotionSensors, ReadmeTablesAreTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "sim_rig_odometry",
                                                        params::markdown_table(odometry_model_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "sim_rig_imu",
                                                        params::markdown_table(imu_model_parameters())));
  EXPECT_TRUE(OdometryModelSettings{}.violations().empty());
  EXPECT_TRUE(ImuModelSettings{}.violations().empty());
}

TEST(MotionSensors, ZeroNoiseOdometryIsTheTruthRebasedAtOdom) {
  const RigDescription rig = motion_rig();
  const Trajectory traj(rig.trajectory, rig.seed);
  MotionSensorModel model(perfect_odometry(), perfect_imu(), rig.seed, traj);
  EXPECT_TRUE(model.T_world_odom().isApprox(rig.trajectory.motion.T_world_start, 1e-12));
  std::size_t n = 0;
  double worst_m = 0.0, worst_v = 0.0, last_t = 0.0;
  // In uneven chunks: the samples do not depend on how the caller slices time.
  for (double t = 0.0137; t < traj.duration_s() + 0.5; t += 0.0137) {
    last_t = t;
    for (const OdometrySample& s : model.odometry_until(t)) {
      ++n;
      EXPECT_NEAR(s.stamp_s, static_cast<double>(n) / 100.0, 1e-12);
      const Eigen::Isometry3d T_world_base = traj.T_world_anchor(s.stamp_s);
      const Eigen::Isometry3d odom_in_world = model.T_world_odom() * s.T_odom_base;
      worst_m = std::max(worst_m, (odom_in_world.translation() - T_world_base.translation()).norm());
      EXPECT_TRUE(odom_in_world.linear().isApprox(T_world_base.linear(), 1e-9)) << s.stamp_s;
      const BodyVelocity v = traj.velocity(s.stamp_s);
      worst_v =
          std::max(worst_v, (s.linear_base_mps - v.linear_mps).norm() + (s.angular_base_rps - v.angular_rps).norm());
    }
  }
  EXPECT_EQ(n, static_cast<std::size_t>(std::floor(last_t * 100.0)));
  EXPECT_TRUE(model.odometry_until(last_t).empty());  // nothing twice
  EXPECT_LT(worst_m, 1e-9);                           // measured ~1e-15 m
  EXPECT_LT(worst_v, 1e-12);
}

TEST(MotionSensors, OdometryDriftFollowsScaleErrorAndYawDrift) {
  const RigDescription rig = motion_rig();
  // The lateral strokes at 0.5 m/s: the position error of a pure scale error is scale_error * the
  // displacement from the start.
  const Trajectory lateral(one_segment(rig, 1), rig.seed);
  OdometryModelSettings o = perfect_odometry();
  o.scale_error = 0.01;
  MotionSensorModel scaled(o, perfect_imu(), rig.seed, lateral);
  double worst_m = 0.0, max_error_m = 0.0;
  for (const OdometrySample& s : scaled.odometry_until(lateral.duration_s())) {
    const Eigen::Vector3d truth = true_odom_base(scaled, lateral, s.stamp_s).translation();
    const Eigen::Vector3d odom = s.T_odom_base.translation();
    worst_m = std::max(worst_m, std::abs((odom - truth).norm() - 0.01 * truth.norm()));
    max_error_m = std::max(max_error_m, (odom - truth).norm());
  }
  EXPECT_LT(worst_m, 1e-12);
  EXPECT_NEAR(max_error_m, 0.01 * 0.3, 1e-9);  // 3 mm at the stroke's end, 0.3 m out
  // Yaw drift alone: heading error = drift * t, exactly (10 s of the lateral motion and standing).
  o = perfect_odometry();
  o.yaw_drift_deg_s = 0.05;
  MotionSensorModel drifting(o, perfect_imu(), rig.seed, lateral);
  const auto samples = drifting.odometry_until(10.0);
  ASSERT_EQ(samples.size(), 1000u);
  for (const OdometrySample& s : samples) {
    const Eigen::Matrix3d R_odom_base =
        drifting.T_world_odom().linear().transpose() * lateral.T_world_anchor(s.stamp_s).linear();
    EXPECT_NEAR(yaw_of(s.T_odom_base.linear()) - yaw_of(R_odom_base), 0.05 * kDegToRad * s.stamp_s, 1e-12);
  }
}

TEST(MotionSensors, DefaultOdometryDriftsSlowlyAndItsCovarianceCoversIt) {
  // 10 s of lateral motion at 0.5 m/s (7.3 s strokes, then standing) with the default errors, 40 seeds.
  const RigDescription rig = motion_rig();
  const Trajectory lateral(one_segment(rig, 1), rig.seed);
  double sum_sq_m2 = 0.0, sum_var_m2 = 0.0, sum_yaw_sq = 0.0, sum_yaw_var = 0.0;
  const int seeds = 40;
  for (int seed = 1; seed <= seeds; ++seed) {
    MotionSensorModel model(OdometryModelSettings{}, ImuModelSettings{}, static_cast<std::uint32_t>(seed), lateral);
    const OdometrySample last = model.odometry_until(10.0).back();
    const Eigen::Isometry3d truth = true_odom_base(model, lateral, 10.0);
    const Eigen::Vector2d e = (last.T_odom_base.translation() - truth.translation()).head<2>();
    sum_sq_m2 += e.squaredNorm();
    sum_var_m2 += last.pose_covariance[0] + last.pose_covariance[7];
    const double yaw_error = yaw_of(last.T_odom_base.linear()) - yaw_of(truth.linear());
    sum_yaw_sq += yaw_error * yaw_error;
    sum_yaw_var += last.pose_covariance[35];
  }
  const double rms_m = std::sqrt(sum_sq_m2 / seeds), predicted_m = std::sqrt(sum_var_m2 / seeds);
  const double rms_yaw_deg = std::sqrt(sum_yaw_sq / seeds) / kDegToRad;
  std::printf(
      "default odometry after 10 s of lateral_0.5 (40 seeds): position error RMS %.2f mm (covariance "
      "%.2f mm), heading RMS %.3f deg (covariance %.3f deg)\n",
      rms_m * 1e3, predicted_m * 1e3, rms_yaw_deg, std::sqrt(sum_yaw_var / seeds) / kDegToRad);
  // Slow drift: a few millimetres in 10 s (noise random walk 3.2 mm, scale 1 % of the displacement,
  // heading 0.5 deg); the covariance within a factor 3 of the error it describes.
  EXPECT_GT(rms_m, 0.001);
  EXPECT_LT(rms_m, 0.015);
  EXPECT_GT(rms_m / predicted_m, 1.0 / 3.0);
  EXPECT_LT(rms_m / predicted_m, 3.0);
  EXPECT_GT(rms_yaw_deg, 0.5 / 3.0);
  EXPECT_LT(rms_yaw_deg, 0.5 * 3.0);
}

TEST(MotionSensors, OneWayDriveDriftsByScaleErrorTimesDistance) {
  // One drive of 10 s (0.5 s ramps, 9 s at 0.5 m/s: 4.75 m) with the default errors, 20 seeds: the
  // along-track error is scale_error * distance (47.5 mm) within the noise's random walk, the
  // cross-track error is the yaw drift's: integral of v * drift * t = 0.5 * 0.05 deg/s * 100 s^2 / 2.
  const RigDescription rig = motion_rig();
  TrajectorySettings t = one_segment(rig, 3);
  t.motion.segments[0].repetitions = 1;
  t.motion.segments[0].cruise_s = 9.0;
  t.motion.segments[0].stop_s = 0.0;
  const Trajectory drive(t, rig.seed);
  ASSERT_NEAR(drive.duration_s(), 10.0, 1e-12);
  double along_sum = 0.0, cross_sum = 0.0;
  const int seeds = 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    MotionSensorModel model(OdometryModelSettings{}, ImuModelSettings{}, static_cast<std::uint32_t>(seed), drive);
    const OdometrySample last = model.odometry_until(10.0).back();
    const Eigen::Vector3d e = last.T_odom_base.translation() - true_odom_base(model, drive, 10.0).translation();
    along_sum += e.x();
    cross_sum += e.y();
  }
  const double distance_m = 4.75;
  const double along_mm = along_sum / seeds * 1e3, cross_mm = cross_sum / seeds * 1e3;
  const double cross_expected_mm = 0.5 * 0.05 * kDegToRad * (10.0 * 10.0 / 2.0) * 1e3;
  std::printf(
      "default odometry, one 10 s drive of %.2f m (20 seeds): along-track error %.1f mm (scale_error * "
      "distance %.1f mm), cross-track %.1f mm (yaw drift %.1f mm)\n",
      distance_m, along_mm, 0.01 * distance_m * 1e3, cross_mm, cross_expected_mm);
  // The mean over 20 seeds: the random walk's 3.2 mm shrinks to 0.7 mm.
  EXPECT_NEAR(along_mm, 0.01 * distance_m * 1e3, 3.0);
  EXPECT_NEAR(cross_mm, cross_expected_mm, 3.0);
}

TEST(MotionSensors, ImuMeasuresSpecificForceAndBodyRate) {
  const RigDescription rig = motion_rig();
  const Trajectory traj(rig.trajectory, rig.seed);
  MotionSensorModel model(perfect_odometry(), perfect_imu(), rig.seed, traj);
  const auto samples = model.imu_until(traj.duration_s());
  ASSERT_EQ(samples.size(), static_cast<std::size_t>(std::floor(traj.duration_s() * 200.0)));
  double worst_rest = 0.0, worst_moving = 0.0, peak_x = 0.0, peak_rate = 0.0;
  std::size_t at_rest = 0;
  for (const ImuSample& s : samples) {
    const BodyVelocity v = traj.velocity(s.stamp_s);
    const Eigen::Vector3d a = traj.acceleration_mps2(s.stamp_s);
    // The wall scene is y-up and base_link z-up: at rest the accelerometer reads +9.81 on z.
    const Eigen::Vector3d expected = a + Eigen::Vector3d(0.0, 0.0, 9.81);
    if (a.norm() == 0.0 && v.linear_mps.norm() == 0.0) {
      ++at_rest;
      worst_rest = std::max(worst_rest, (s.linear_accel_base_mps2 - Eigen::Vector3d(0.0, 0.0, 9.81)).norm());
    }
    worst_moving = std::max(worst_moving, (s.linear_accel_base_mps2 - expected).norm());
    worst_moving = std::max(worst_moving, (s.angular_base_rps - v.angular_rps).norm());
    peak_x = std::max(peak_x, std::abs(s.linear_accel_base_mps2.x()));
    peak_rate = std::max(peak_rate, std::abs(s.angular_base_rps.z()));
    const Eigen::Matrix3d R_odom_base = true_odom_base(model, traj, s.stamp_s).linear();
    EXPECT_TRUE(s.q_odom_base.toRotationMatrix().isApprox(R_odom_base, 1e-9)) << s.stamp_s;
  }
  EXPECT_GT(at_rest, 200u);
  EXPECT_LT(worst_rest, 1e-12);
  EXPECT_LT(worst_moving, 1e-12);
  EXPECT_NEAR(peak_x, 1.0, 1e-12);                  // 1 m/s^2 ramps of the lateral and stop-and-go phases
  EXPECT_NEAR(peak_rate, 20.0 * kDegToRad, 1e-12);  // turn_20
  // The corner scene is z-up: the same gravity reading (plus the first stroke's 1 m/s^2 on x).
  const RigDescription corner = load_rig(test::params_file("sim_rig_corner_motion.yaml"));
  MotionSensorModel corner_model(perfect_odometry(), perfect_imu(), corner.seed,
                                 Trajectory(corner.trajectory, corner.seed));
  const ImuSample first = corner_model.imu_until(0.005).front();
  EXPECT_LT((first.linear_accel_base_mps2 - Eigen::Vector3d(1.0, 0.0, 9.81)).norm(), 1e-12);
}

TEST(MotionSensors, ImuBiasNoiseAndSaturation) {
  const RigDescription rig = motion_rig();
  const Trajectory traj(rig.trajectory, rig.seed);
  // Bias: the mean over the first 10 s (at rest at t = 0 only; compare with the noise-free reading).
  ImuModelSettings biased;
  MotionSensorModel noisy(perfect_odometry(), biased, 5, traj);
  MotionSensorModel clean(perfect_odometry(), perfect_imu(), 5, traj);
  const auto a = noisy.imu_until(10.0), b = clean.imu_until(10.0);
  ASSERT_EQ(a.size(), b.size());
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero(), accel_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_sq = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d dg = a[i].angular_base_rps - b[i].angular_base_rps;
    gyro_mean += dg;
    gyro_sq += dg.cwiseProduct(dg);
    accel_mean += a[i].linear_accel_base_mps2 - b[i].linear_accel_base_mps2;
  }
  const double n = static_cast<double>(a.size());
  gyro_mean /= n;
  accel_mean /= n;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::abs(noisy.gyro_bias_rps()(i)), biased.gyro_bias_deg_s * kDegToRad, 1e-15);
    // Mean = bias within 4 standard errors of the noise (0.1 deg/s / sqrt(2000)).
    EXPECT_NEAR(gyro_mean(i), noisy.gyro_bias_rps()(i), 4.0 * biased.gyro_noise_deg_s * kDegToRad / std::sqrt(n));
    EXPECT_NEAR(accel_mean(i), noisy.accel_bias_mps2()(i), 4.0 * biased.accel_noise_mps2 / std::sqrt(n));
    const double sigma = std::sqrt(gyro_sq(i) / n - gyro_mean(i) * gyro_mean(i));
    EXPECT_NEAR(sigma, biased.gyro_noise_deg_s * kDegToRad, 0.1 * biased.gyro_noise_deg_s * kDegToRad);
  }
  EXPECT_DOUBLE_EQ(a[0].angular_velocity_covariance[0], std::pow(biased.gyro_noise_deg_s * kDegToRad, 2));
  EXPECT_DOUBLE_EQ(a[0].linear_acceleration_covariance[8], std::pow(biased.accel_noise_mps2, 2));
  // Saturation: limits below the turn's 20 deg/s and gravity clamp those axes exactly.
  ImuModelSettings low = perfect_imu();
  low.gyro_saturation_deg_s = 10.0;
  low.accel_saturation_mps2 = 5.0;
  MotionSensorModel saturated(perfect_odometry(), low, 5, traj);
  double peak_rate = 0.0;
  for (const ImuSample& s : saturated.imu_until(traj.duration_s())) {
    EXPECT_DOUBLE_EQ(s.linear_accel_base_mps2.z(), 5.0);
    EXPECT_LE(std::abs(s.linear_accel_base_mps2.x()), 5.0);
    peak_rate = std::max(peak_rate, std::abs(s.angular_base_rps.z()));
  }
  EXPECT_DOUBLE_EQ(peak_rate, 10.0 * kDegToRad);
}

TEST(MotionSensors, DeterministicPerSeedAndIndependentOfCallOrder) {
  const RigDescription rig = motion_rig();
  const Trajectory traj(rig.trajectory, rig.seed);
  MotionSensorModel a(OdometryModelSettings{}, ImuModelSettings{}, 9, traj);
  MotionSensorModel b(OdometryModelSettings{}, ImuModelSettings{}, 9, traj);
  MotionSensorModel c(OdometryModelSettings{}, ImuModelSettings{}, 10, traj);
  // a reads odometry first, b interleaves IMU reads: the same samples.
  const auto odom_a = a.odometry_until(5.0);
  const auto imu_a = a.imu_until(5.0);
  std::vector<OdometrySample> odom_b;
  std::vector<ImuSample> imu_b;
  for (int k = 1; k <= 50; ++k) {
    const double t = k / 10.0;
    for (const auto& s : b.imu_until(t)) imu_b.push_back(s);
    for (const auto& s : b.odometry_until(t)) odom_b.push_back(s);
  }
  ASSERT_EQ(odom_a.size(), 500u);
  ASSERT_EQ(odom_b.size(), odom_a.size());
  ASSERT_EQ(imu_b.size(), imu_a.size());
  for (std::size_t i = 0; i < odom_a.size(); ++i) {
    EXPECT_EQ(odom_a[i].stamp_s, odom_b[i].stamp_s);
    EXPECT_TRUE(odom_a[i].T_odom_base.isApprox(odom_b[i].T_odom_base, 0.0));
    EXPECT_EQ(odom_a[i].linear_base_mps, odom_b[i].linear_base_mps);
  }
  for (std::size_t i = 0; i < imu_a.size(); ++i) EXPECT_EQ(imu_a[i].angular_base_rps, imu_b[i].angular_base_rps);
  const auto odom_c = c.odometry_until(5.0);
  EXPECT_NE(odom_c.back().T_odom_base.translation(), odom_a.back().T_odom_base.translation());
}

TEST(MotionSensors, RefusesANonBaseTrajectoryAndBadSettings) {
  const RigDescription rig = motion_rig();
  TrajectorySettings camera_anchored = rig.trajectory;
  camera_anchored.anchor = TrajectoryAnchor::camera;
  EXPECT_THROW(MotionSensorModel(OdometryModelSettings{}, ImuModelSettings{}, 1, Trajectory(camera_anchored, 1)),
               std::invalid_argument);
  OdometryModelSettings o;
  o.rate_hz = 0.0;
  ImuModelSettings i;
  i.gyro_saturation_deg_s = -1.0;
  const std::string msg =
      test::invalid_argument_message([&] { MotionSensorModel(o, i, 1, Trajectory(rig.trajectory, 1)); });
  EXPECT_NE(msg.find("odometry.rate_hz"), std::string::npos) << msg;
  EXPECT_NE(msg.find("imu.gyro_saturation_deg_s"), std::string::npos) << msg;
}

}  // namespace
}  // namespace mpar::sim_rig
