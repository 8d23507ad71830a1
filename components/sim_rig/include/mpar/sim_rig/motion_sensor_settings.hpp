// SPDX-License-Identifier: Apache-2.0
#pragma once

// Settings of the simulated wheel odometry and IMU (the rig file's optional `odometry:` and `imu:`
// blocks). Separate from motion_sensors.hpp so that rig.hpp can hold them without the model.

#include <mpar/params/param_table.hpp>

#include <string>
#include <vector>

namespace mpar::sim_rig {

/// Wheel odometry of the base: the true body velocities integrated with noise, a scale error and a
/// heading drift, so that its pose drifts slowly from the truth like real wheel odometry.
struct OdometryModelSettings {
  double rate_hz = 100.0;            ///< samples per second; stamps are k / rate_hz, k >= 1
  double linear_noise_mps = 0.01;    ///< white noise on the base's x and y speed (per sample, 1 sigma)
  double angular_noise_deg_s = 0.5;  ///< white noise on the yaw rate (per sample, 1 sigma)
  double scale_error = 0.01;         ///< wheels read (1 + scale_error) times the true distance
  double yaw_drift_deg_s = 0.05;     ///< constant heading drift added to the yaw rate

  std::vector<std::string> violations(const std::string& key_prefix = "") const;
};

/// A 6-axis IMU at the base_link origin, in base_link axes.
struct ImuModelSettings {
  double rate_hz = 200.0;                ///< samples per second; stamps are k / rate_hz, k >= 1
  double gyro_noise_deg_s = 0.1;         ///< white noise per axis and sample (1 sigma)
  double accel_noise_mps2 = 0.05;        ///< white noise per axis and sample (1 sigma)
  double gyro_bias_deg_s = 0.05;         ///< constant bias per axis, magnitude; the sign per axis is seeded
  double accel_bias_mps2 = 0.02;         ///< constant bias per axis, magnitude; the sign per axis is seeded
  double gyro_saturation_deg_s = 250.0;  ///< each axis is clamped to +-this
  double accel_saturation_mps2 = 40.0;   ///< each axis is clamped to +-this
  double gravity_mps2 = 9.81;            ///< along -z of the base at t = 0 (the base stands on level ground)

  std::vector<std::string> violations(const std::string& key_prefix = "") const;
};

/// Parameter tables (rig file keys of the `odometry:` / `imu:` blocks); the README tables come from them.
const params::Table<OdometryModelSettings>& odometry_model_parameters();
const params::Table<ImuModelSettings>& imu_model_parameters();

}  // namespace mpar::sim_rig
