// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/motion_sensors.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpar::sim_rig {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Variance reported for what the model does not corrupt (z, roll, pitch of a planar base) or for
// a zero noise setting: small but invertible for a consumer's filter.
constexpr double kFloorVariance = 1e-9;

double clamp_abs(double v, double limit) { return std::clamp(v, -limit, limit); }

void set_diagonal(std::array<double, 36>& m, const std::array<double, 6>& d) {
  m.fill(0.0);
  for (std::size_t i = 0; i < 6; ++i) m[i * 6 + i] = std::max(d[i], kFloorVariance);
}

void set_diagonal(std::array<double, 9>& m, double d) {
  m.fill(0.0);
  for (std::size_t i = 0; i < 3; ++i) m[i * 3 + i] = std::max(d, kFloorVariance);
}

}  // namespace

const params::Table<OdometryModelSettings>& odometry_model_parameters() {
  using S = OdometryModelSettings;
  static const params::Table<S> table = {
      params::field("rate_hz", &S::rate_hz, "Hz", "odometry samples per second (stamps k / rate_hz)")
          .range(1.0, 1000.0),
      params::field("linear_noise_mps", &S::linear_noise_mps, "m/s",
                    "white noise on the base's x and y speed per sample (1 sigma); integrates to a random walk")
          .range(0.0, 1.0),
      params::field("angular_noise_deg_s", &S::angular_noise_deg_s, "deg/s",
                    "white noise on the yaw rate per sample (1 sigma)")
          .range(0.0, 90.0),
      params::field("scale_error", &S::scale_error, "",
                    "wheels read (1 + scale_error) times the true distance (0.01: 1 % long, 1 cm per metre)")
          .range(-0.5, 0.5),
      params::field("yaw_drift_deg_s", &S::yaw_drift_deg_s, "deg/s", "constant heading drift added to the yaw rate")
          .range(-10.0, 10.0),
  };
  return table;
}

const params::Table<ImuModelSettings>& imu_model_parameters() {
  using S = ImuModelSettings;
  static const params::Table<S> table = {
      params::field("rate_hz", &S::rate_hz, "Hz", "IMU samples per second (stamps k / rate_hz)").range(1.0, 4000.0),
      params::field("gyro_noise_deg_s", &S::gyro_noise_deg_s, "deg/s", "gyro white noise per axis and sample (1 sigma)")
          .range(0.0, 90.0),
      params::field("accel_noise_mps2", &S::accel_noise_mps2, "m/s^2",
                    "accelerometer white noise per axis and sample (1 sigma)")
          .range(0.0, 10.0),
      params::field("gyro_bias_deg_s", &S::gyro_bias_deg_s, "deg/s",
                    "constant gyro bias per axis (magnitude; seeded sign per axis)")
          .range(0.0, 10.0),
      params::field("accel_bias_mps2", &S::accel_bias_mps2, "m/s^2",
                    "constant accelerometer bias per axis (magnitude; seeded sign per axis)")
          .range(0.0, 5.0),
      params::field("gyro_saturation_deg_s", &S::gyro_saturation_deg_s, "deg/s", "each gyro axis clamps at +-this")
          .above(0.0),
      params::field("accel_saturation_mps2", &S::accel_saturation_mps2, "m/s^2",
                    "each accelerometer axis clamps at +-this")
          .above(0.0),
      params::field("gravity_mps2", &S::gravity_mps2, "m/s^2",
                    "gravity, along -z of the base at t = 0 (the base stands on level ground)")
          .range(0.0, 20.0),
  };
  return table;
}

std::vector<std::string> OdometryModelSettings::violations(const std::string& key_prefix) const {
  return params::violations(odometry_model_parameters(), *this, key_prefix);
}

std::vector<std::string> ImuModelSettings::violations(const std::string& key_prefix) const {
  return params::violations(imu_model_parameters(), *this, key_prefix);
}

MotionSensorModel::MotionSensorModel(const OdometryModelSettings& odometry, const ImuModelSettings& imu,
                                     std::uint32_t seed, const Trajectory& base_motion)
    : odometry_(odometry),
      imu_(imu),
      motion_(base_motion),
      // Separate streams: the odometry's noise never depends on how often the IMU was read.
      odometry_rng_(seed ^ 0x0d0e7c11U),
      imu_rng_(seed ^ 0x1a2b3c4dU) {
  if (base_motion.anchor() != TrajectoryAnchor::base) {
    throw std::invalid_argument("MotionSensorModel: the trajectory must move the base (trajectory.anchor: base)");
  }
  std::vector<std::string> v = odometry.violations("odometry.");
  const auto vi = imu.violations("imu.");
  v.insert(v.end(), vi.begin(), vi.end());
  params::throw_if_any("MotionSensorModel settings", v);
  T_world_odom_ = motion_.T_world_anchor(0.0);
  odometry_T_world_base_previous_ = T_world_odom_;
  gravity_world_mps2_ = -imu_.gravity_mps2 * T_world_odom_.linear().col(2);
  std::mt19937 bias_rng(seed ^ 0x5eed0b1aU);
  std::bernoulli_distribution positive(0.5);
  for (int i = 0; i < 3; ++i) {
    gyro_bias_rps_(i) = (positive(bias_rng) ? 1.0 : -1.0) * imu_.gyro_bias_deg_s * kDegToRad;
    accel_bias_mps2_(i) = (positive(bias_rng) ? 1.0 : -1.0) * imu_.accel_bias_mps2;
  }
}

std::vector<OdometrySample> MotionSensorModel::odometry_until(double t_s) {
  std::vector<OdometrySample> out;
  const double dt = 1.0 / odometry_.rate_hz;
  std::normal_distribution<double> unit(0.0, 1.0);
  const double linear_sigma = odometry_.linear_noise_mps;
  const double angular_sigma = odometry_.angular_noise_deg_s * kDegToRad;
  const double drift_rps = odometry_.yaw_drift_deg_s * kDegToRad;
  while (static_cast<double>(odometry_k_ + 1) / odometry_.rate_hz <= t_s) {
    ++odometry_k_;
    const double t = static_cast<double>(odometry_k_) / odometry_.rate_hz;
    const Eigen::Isometry3d T_world_base = motion_.T_world_anchor(t);
    // The true motion since the last sample in the last sample's base axes: integrating it exactly
    // makes zero-noise odometry equal the truth; errors enter as wheel odometry's do.
    const Eigen::Isometry3d step = odometry_T_world_base_previous_.inverse() * T_world_base;
    odometry_T_world_base_previous_ = T_world_base;
    const Eigen::Vector3d noise_v(linear_sigma * unit(odometry_rng_), linear_sigma * unit(odometry_rng_), 0.0);
    const double noise_w = angular_sigma * unit(odometry_rng_);
    Eigen::Isometry3d measured = Eigen::Isometry3d::Identity();
    measured.translation() = (1.0 + odometry_.scale_error) * step.translation() + dt * noise_v;
    measured.linear() =
        Eigen::AngleAxisd((drift_rps + noise_w) * dt, Eigen::Vector3d::UnitZ()).toRotationMatrix() * step.linear();
    odometry_T_odom_base_ = odometry_T_odom_base_ * measured;
    odometry_random_variance_xy_m2_ += (linear_sigma * dt) * (linear_sigma * dt);
    odometry_random_variance_yaw_rad2_ += (angular_sigma * dt) * (angular_sigma * dt);

    const BodyVelocity truth = motion_.velocity(t);
    OdometrySample s;
    s.stamp_s = t;
    s.T_odom_base = odometry_T_odom_base_;
    s.linear_base_mps = (1.0 + odometry_.scale_error) * truth.linear_mps + noise_v;
    s.angular_base_rps = truth.angular_rps + Eigen::Vector3d(0.0, 0.0, drift_rps + noise_w);
    // Diagonal; x, y from the noise's random walk and the scale error, which makes the position
    // (1 + scale_error) times the displacement from the start (systematic, so scale_error * the
    // displacement per axis); yaw from noise and drift. Heading error's effect on x, y is not included.
    const Eigen::Vector3d scale_m =
        odometry_.scale_error / (1.0 + odometry_.scale_error) * odometry_T_odom_base_.translation();
    const double drift_rad = drift_rps * t;
    set_diagonal(s.pose_covariance, {odometry_random_variance_xy_m2_ + scale_m.x() * scale_m.x(),
                                     odometry_random_variance_xy_m2_ + scale_m.y() * scale_m.y(), 0.0, 0.0, 0.0,
                                     odometry_random_variance_yaw_rad2_ + drift_rad * drift_rad});
    const double scale_v = odometry_.scale_error * truth.linear_mps.norm();
    const double v2 = linear_sigma * linear_sigma + scale_v * scale_v;
    set_diagonal(s.twist_covariance, {v2, v2, 0.0, 0.0, 0.0, angular_sigma * angular_sigma + drift_rps * drift_rps});
    out.push_back(s);
  }
  return out;
}

std::vector<ImuSample> MotionSensorModel::imu_until(double t_s) {
  std::vector<ImuSample> out;
  const double dt = 1.0 / imu_.rate_hz;
  std::normal_distribution<double> unit(0.0, 1.0);
  const double gyro_sigma = imu_.gyro_noise_deg_s * kDegToRad;
  const double gyro_limit = imu_.gyro_saturation_deg_s * kDegToRad;
  while (static_cast<double>(imu_k_ + 1) / imu_.rate_hz <= t_s) {
    ++imu_k_;
    const double t = static_cast<double>(imu_k_) / imu_.rate_hz;
    const Eigen::Isometry3d T_world_base = motion_.T_world_anchor(t);
    const Eigen::Matrix3d R_world_base = T_world_base.linear();
    Eigen::Vector3d gyro_noise, accel_noise;
    for (int i = 0; i < 3; ++i) gyro_noise(i) = gyro_sigma * unit(imu_rng_);
    for (int i = 0; i < 3; ++i) accel_noise(i) = imu_.accel_noise_mps2 * unit(imu_rng_);
    // Specific force: what the proof mass feels, acceleration minus gravity, in base axes.
    const Eigen::Vector3d specific_force =
        motion_.acceleration_mps2(t) - R_world_base.transpose() * gravity_world_mps2_;
    const Eigen::Vector3d gyro = motion_.velocity(t).angular_rps + gyro_bias_rps_ + gyro_noise;
    const Eigen::Vector3d accel = specific_force + accel_bias_mps2_ + accel_noise;
    ImuSample s;
    s.stamp_s = t;
    for (int i = 0; i < 3; ++i) {
      s.angular_base_rps(i) = clamp_abs(gyro(i), gyro_limit);
      s.linear_accel_base_mps2(i) = clamp_abs(accel(i), imu_.accel_saturation_mps2);
    }
    // Heading from the integrated z gyro error (no magnetometer); roll and pitch gravity-referenced.
    imu_yaw_error_rad_ += (gyro_bias_rps_.z() + gyro_noise.z()) * dt;
    const Eigen::Matrix3d R_odom_base = T_world_odom_.linear().transpose() * R_world_base;
    s.q_odom_base = Eigen::Quaterniond(
        Eigen::AngleAxisd(imu_yaw_error_rad_, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_odom_base);
    s.q_odom_base.normalize();
    set_diagonal(s.angular_velocity_covariance, gyro_sigma * gyro_sigma);
    set_diagonal(s.linear_acceleration_covariance, imu_.accel_noise_mps2 * imu_.accel_noise_mps2);
    out.push_back(s);
  }
  return out;
}

}  // namespace mpar::sim_rig
