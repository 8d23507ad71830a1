// SPDX-License-Identifier: Apache-2.0
#pragma once

// Simulated wheel odometry and IMU of the robot base, from a trajectory that moves base_link.
// Middleware-free: the sim node converts the samples to nav_msgs/Odometry and sensor_msgs/Imu.

#include <mpar/sim_rig/motion_sensor_settings.hpp>
#include <mpar/sim_rig/trajectory.hpp>

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

namespace mpar::sim_rig {

/// One odometry reading (nav_msgs/Odometry: header.frame_id odom, child_frame_id base_link).
struct OdometrySample {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_base_mps = Eigen::Vector3d::Zero();   ///< twist in base_link axes
  Eigen::Vector3d angular_base_rps = Eigen::Vector3d::Zero();  ///< twist in base_link axes
  /// Row-major 6x6, ROS order x y z rx ry rz (pose in odom axes, twist in base_link axes).
  std::array<double, 36> pose_covariance{}, twist_covariance{};
};

/// One IMU reading (sensor_msgs/Imu, frame base_link).
struct ImuSample {
  double stamp_s = 0.0;
  /// Orientation: the true one relative to odom with the heading error of the integrated z gyro
  /// error (bias + noise); roll and pitch are gravity-referenced (true).
  Eigen::Quaterniond q_odom_base = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_base_rps = Eigen::Vector3d::Zero();        ///< gyro, clamped at saturation
  Eigen::Vector3d linear_accel_base_mps2 = Eigen::Vector3d::Zero();  ///< specific force, clamped
  std::array<double, 9> angular_velocity_covariance{}, linear_acceleration_covariance{};  ///< row-major 3x3
};

/// Odometry and IMU readings of a base moving along `base_motion` (its anchor must be `base`;
/// throws std::invalid_argument otherwise or for invalid settings). Deterministic for a seed;
/// odometry and IMU draw from their own streams, so the order of the calls does not matter.
class MotionSensorModel {
 public:
  MotionSensorModel(const OdometryModelSettings& odometry, const ImuModelSettings& imu, std::uint32_t seed,
                    const Trajectory& base_motion);

  /// Every odometry sample with stamp in (previous call's t_s, t_s], in order (stamps k / rate_hz, k >= 1).
  std::vector<OdometrySample> odometry_until(double t_s);
  /// Every IMU sample with stamp in (previous call's t_s, t_s], in order.
  std::vector<ImuSample> imu_until(double t_s);
  /// The true T_world_base at t = 0, where odometry starts (T_odom_base(0) = identity).
  Eigen::Isometry3d T_world_odom() const { return T_world_odom_; }
  /// The constant biases drawn for this seed (base_link axes), for tests and reports.
  const Eigen::Vector3d& gyro_bias_rps() const { return gyro_bias_rps_; }
  const Eigen::Vector3d& accel_bias_mps2() const { return accel_bias_mps2_; }

 private:
  OdometryModelSettings odometry_;
  ImuModelSettings imu_;
  Trajectory motion_;
  Eigen::Isometry3d T_world_odom_;
  Eigen::Vector3d gravity_world_mps2_;
  Eigen::Vector3d gyro_bias_rps_, accel_bias_mps2_;
  std::mt19937 odometry_rng_, imu_rng_;
  // Odometry state.
  std::int64_t odometry_k_ = 0;
  Eigen::Isometry3d odometry_T_odom_base_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d odometry_T_world_base_previous_;
  double odometry_random_variance_xy_m2_ = 0.0;
  double odometry_random_variance_yaw_rad2_ = 0.0;
  // IMU state.
  std::int64_t imu_k_ = 0;
  double imu_yaw_error_rad_ = 0.0;
};

}  // namespace mpar::sim_rig
