// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <string>
#include <vector>

#include "mpar/pose_prediction/pose_predictor.hpp"

namespace mpar::pose_prediction {

const params::Table<PredictorSettings>& predictor_parameters() {
  using S = PredictorSettings;
  static const params::Table<S> table = {
      params::field("max_horizon_s", &S::max_horizon_s, "s",
                    "never extrapolate further past the newest measurement used: then stale (dark)")
          .above(0.0),
      params::field("max_vision_age_s", &S::max_vision_age_s, "s", "no vision pose for longer: stale").above(0.0),
      params::field("min_vision_samples", &S::min_vision_samples, "",
                    "vision poses since reset before the first prediction (velocity needs two)")
          .range(1, 100),
      params::field("odometry_timeout_s", &S::odometry_timeout_s, "s",
                    "newest odometry older than this at t_now: vision only")
          .above(0.0),
      params::field("clock_tolerance_s", &S::clock_tolerance_s, "s",
                    "odometry/IMU stamp this far from t_now: another clock, refused")
          .above(0.0),
      params::field("jump_threshold_m", &S::jump_threshold_m, "m",
                    "odometry step beyond twist*dt by more: jump (vision only until re-anchored)")
          .above(0.0),
      params::field("jump_threshold_deg", &S::jump_threshold_deg, "deg", "the same for the rotation").above(0.0),
      params::field("vision_sigma_position_m", &S::vision_sigma_position_m, "m",
                    "vision position 1-sigma per axis when a sample brings no covariance")
          .above(0.0),
      params::field("vision_sigma_rotation_deg", &S::vision_sigma_rotation_deg, "deg",
                    "vision rotation 1-sigma per axis when a sample brings no covariance")
          .above(0.0),
      params::field("accel_noise_mps2", &S::accel_noise_mps2, "m/s^2/sqrt(Hz)",
                    "white linear acceleration of the vision-only model: faster reaction vs noisier prediction")
          .above(0.0),
      params::field("angular_accel_noise_deg_s2", &S::angular_accel_noise_deg_s2, "deg/s^2/sqrt(Hz)",
                    "white angular acceleration of the vision-only model")
          .above(0.0),
      params::field("initial_speed_sigma_mps", &S::initial_speed_sigma_mps, "m/s",
                    "linear velocity prior at the first vision pose")
          .above(0.0),
      params::field("initial_angular_sigma_deg_s", &S::initial_angular_sigma_deg_s, "deg/s",
                    "angular velocity prior at the first vision pose")
          .above(0.0),
      params::field("odometry_drift_m", &S::odometry_drift_m, "m/sqrt(s)",
                    "random walk of T_world_odom at the robot: trust in odometry between vision poses")
          .above(0.0),
      params::field("odometry_drift_deg", &S::odometry_drift_deg, "deg/sqrt(s)", "random walk of its rotation")
          .above(0.0),
      params::field("gyro_saturation_deg_s", &S::gyro_saturation_deg_s, "deg/s",
                    "a gyro axis at or above this: sample saturated, not used")
          .above(0.0),
      params::field("accel_saturation_mps2", &S::accel_saturation_mps2, "m/s^2",
                    "an accelerometer axis at or above this: sample saturated, not used")
          .above(0.0),
      params::field("use_imu", &S::use_imu, "", "IMU angular rate for the extrapolation past the newest odometry"),
      params::field("gyro_bias_rate", &S::gyro_bias_rate, "",
                    "weight of each IMU sample in the gyro bias estimate (against odometry's rate)")
          .range(0.0, 1.0),
      params::field("buffer_length", &S::buffer_length, "", "odometry samples kept for the delayed vision poses")
          .range(2, 100000),
      params::field("accel_window_s", &S::accel_window_s, "s",
                    "past the newest odometry: quadratic fit to the odometry positions of this window, up to the "
                    "fitted stop (0 = the newest twist held)")
          .range(0.0, 1.0),
  };
  return table;
}

void PredictorSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(predictor_parameters(), *this);
  // A prediction must be possible within the vision age: the horizon is measured from the newest
  // measurement, so a horizon beyond the age bound would never be reached by the vision path.
  if (std::isfinite(max_horizon_s) && std::isfinite(max_vision_age_s) && max_horizon_s > max_vision_age_s) {
    errors.push_back("max_horizon_s = " + params::to_string(max_horizon_s) +
                     ": must be <= max_vision_age_s = " + params::to_string(max_vision_age_s));
  }
  params::throw_if_any(source.empty() ? "pose predictor settings" : source, errors);
}

}  // namespace mpar::pose_prediction
