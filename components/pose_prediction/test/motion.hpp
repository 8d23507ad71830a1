// SPDX-License-Identifier: Apache-2.0
#pragma once

// Known motions of a simulated base and the sensor streams a run feeds the predictor (vision late
// and noisy, odometry with scale drift and noise, IMU with bias), on a 1 ms grid.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "mpar/pose_prediction/pose_predictor.hpp"

namespace mpar::pose_prediction::test {

enum class Motion {
  lateral,      ///< along the wall at speed_mps
  turning,      ///< in place about the base's up axis at yaw_rate_deg_s (camera 0.1 m ahead, 0.5 m up)
  stop_and_go,  ///< 1 m/s^2 to speed_mps, hold 1 s, 1 m/s^2 to a stop, stand 1 s, again
  random,       ///< white-acceleration body twist (the vision-only model itself), for NEES
};

struct RunConfig {
  Motion motion = Motion::lateral;
  double speed_mps = 0.5;
  double yaw_rate_deg_s = 20.0;
  double duration_s = 6.0;
  double vision_rate_hz = 30.0;
  double vision_delay_s = 0.04;  ///< delivery after the exposure stamp
  double odometry_rate_hz = 100.0;
  double imu_rate_hz = 200.0;
  double refresh_hz = 60.0;  ///< a prediction per refresh
  double horizon_s = 0.05;   ///< photon time - refresh time
  bool odometry = true;
  bool imu = true;
  double sigma_position_m = 0.0005;
  double sigma_rotation_deg = 0.05;
  double odometry_scale_error = 0.01;  ///< odometry reports 1 % more motion than made
  double odometry_twist_noise_mps = 0.005;
  double gyro_bias_deg_s = 0.5;
  double gyro_noise_deg_s = 0.1;
  bool identity_extrinsics = false;  ///< camera = base (the random motion's NEES)
  double random_accel_mps2 = 1.0;    ///< random motion: its white acceleration (m/s^2/sqrt(Hz))
  double random_angular_deg_s2 = 20.0;
  double first_prediction_s = 1.0;  ///< scoring starts here (filters settled)
  std::uint32_t seed = 1;
};

struct RunResult {
  std::vector<double> error_mm;       ///< camera position error at the photon time
  std::vector<double> axis_error_mm;  ///< error of the optical axis' point 1 m ahead (position + rotation)
  std::vector<double> nees;           ///< 6-dof NEES of each scored prediction
  std::vector<double> t_s;            ///< photon time of each scored prediction
  int from_odometry = 0;
  int from_vision = 0;
  int unusable = 0;
};

/// Feeds the streams of `config` in delivery order and predicts at each refresh.
RunResult run(const RunConfig& config, const PredictorSettings& settings);

/// The q-quantile (0..1) of `v` (nearest rank).
double percentile(std::vector<double> v, double q);
double mean(const std::vector<double>& v);

/// The rig's extrinsics of the runs: camera 0.1 m ahead, 0.5 m above the base, looking forward.
Eigen::Isometry3d rig_T_base_camera();

}  // namespace mpar::pose_prediction::test
