// SPDX-License-Identifier: Apache-2.0
#pragma once

// The pose predictor (issue 15): the camera pose at the photon time of a projector frame, from
// vision poses that arrive late (stamped at mid-exposure, delivered after detection and pose) and,
// when available, wheel odometry and an IMU that arrive nearly on time. Middleware-free.
//
// Contract
// - Two estimators run side by side; predict() answers with the best one available:
//   * odometry (delayed-state fusion): odometry is buffered; each vision pose at t_v is paired with
//     T_odom_base(t_v) interpolated on SE(3) in the buffer, which measures
//       T_world_odom = T_world_camera(t_v) * T_base_camera^-1 * T_odom_base(t_v)^-1.
//     An error-state EKF estimates T_world_odom with a random-walk drift between updates
//     (odometry_drift_m / _deg per sqrt(s)). The prediction is
//       T_world_camera(t) = T_world_odom * T_odom_base(t) * T_base_camera,
//     T_odom_base(t) interpolated in the buffer, or extrapolated past the newest odometry with its
//     body twist (the angular rate from the IMU when use_imu and the IMU is fresh and unsaturated).
//   * vision only: a constant-velocity EKF on SE(3) (pose + body twist, white-acceleration process
//     noise), updated at each vision stamp and propagated to t_target.
// - Covariance convention of every 6x6 here (VisionSample, Prediction): order (rx ry rz x y z);
//   rotation error in rad about the world axes (R_true = Exp(dθ) R), then the error in m of the
//   frame's origin in world (p_true = p + dp). A zero VisionSample covariance means "use the
//   settings' vision sigmas".
// - Time: every stamp in seconds on one clock. Vision must come in stamp order (a stamp not newer
//   than the last accepted is refused, stale); odometry and IMU each in stamp order.
// - Bounds: predict() never extrapolates more than max_horizon_s past the newest measurement it
//   uses (vision: the last vision stamp; odometry: the newest odometry stamp): then stale, no pose.
//   No vision for max_vision_age_s (t_now - last vision stamp): stale. No vision since
//   construction or reset() (or fewer than min_vision_samples): not_initialised.
// - Fallback: odometry older than odometry_timeout_s at t_now, on another clock (|stamp - t_now| >
//   clock_tolerance_s), after a jump (until the next vision pose re-anchors it) or not yet anchored:
//   the vision-only estimator answers. It answers with code degraded (detail: why) once odometry
//   has been received (accepted or refused) since the last reset, with ok when odometry never was.
// - Bad input never throws (only bad settings do): each add_*() returns an Outcome naming the
//   sample and the rule, and status() counts it. Codes: invalid_input (NaN/inf, non-rigid
//   rotation, bad covariance), stale (stamp not newer than the previous one, another clock),
//   quality_gate (odometry jump; IMU saturation).
// - Not thread-safe: one caller, or a mutex around every call.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>
#include <string>

namespace mpar::pose_prediction {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// What the predictor trades; the defaults are the member initialisers, the rules are in
/// predictor_parameters() (src/settings.cpp).
struct PredictorSettings {
  double max_horizon_s = 0.15;              ///< never extrapolate further past the newest measurement used
  double max_vision_age_s = 0.5;            ///< no vision pose for longer: stale
  int min_vision_samples = 3;               ///< vision poses since reset before the first prediction
  double odometry_timeout_s = 0.1;          ///< newest odometry older than this at t_now: vision only
  double clock_tolerance_s = 0.5;           ///< |odometry/IMU stamp - t_now| beyond this: another clock
  double jump_threshold_m = 0.05;           ///< odometry step inconsistent with twist * dt by more: jump
  double jump_threshold_deg = 5.0;          ///< same for the rotation
  double vision_sigma_position_m = 0.0005;  ///< 1-sigma per axis when a sample brings no covariance
  double vision_sigma_rotation_deg = 0.05;  ///< 1-sigma per axis when a sample brings no covariance
  /// White linear acceleration of the constant-velocity model, m/s^2/sqrt(Hz): 0.1 gave the lowest
  /// median and max on the benched motions (bench_pose_prediction; 0.3 and 1 follow noise more).
  double accel_noise_mps2 = 0.1;
  double angular_accel_noise_deg_s2 = 20.0;  ///< white angular acceleration, deg/s^2/sqrt(Hz)
  double initial_speed_sigma_mps = 1.0;      ///< twist prior at the first vision pose
  double initial_angular_sigma_deg_s = 45.0;
  double odometry_drift_m = 0.002;       ///< random walk of T_world_odom, m/sqrt(s), at the robot
  double odometry_drift_deg = 0.05;      ///< random walk of T_world_odom, deg/sqrt(s)
  double gyro_saturation_deg_s = 500.0;  ///< |any gyro axis| at or above: saturated, not used
  double accel_saturation_mps2 = 156.0;  ///< |any accelerometer axis| at or above (16 g): saturated
  bool use_imu = true;                   ///< IMU angular rate for extrapolation past the odometry
  double gyro_bias_rate = 0.02;          ///< weight of each IMU sample in the gyro bias estimate
  int buffer_length = 400;               ///< odometry samples kept (4 s at 100 Hz)
  /// Past the newest odometry, the position follows a quadratic fitted to the odometry positions
  /// of this last window (the robot's acceleration, which a held twist misses: 3 mm over 80 ms at
  /// 1 m/s^2), never past the moment the fitted speed reaches zero (no overshoot after a stop).
  /// 0 = the newest twist held.
  double accel_window_s = 0.1;

  /// Throws one std::invalid_argument naming `source` and every rule broken (table + cross-field).
  void validate(const std::string& source = "") const;
};

/// The table of PredictorSettings: the node's parameters, validate() and the README come from it.
const params::Table<PredictorSettings>& predictor_parameters();

/// A camera pose measured by vision, stamped at mid-exposure.
struct VisionSample {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Zero();  ///< (rx ry rz x y z), see the header; zero = settings' sigmas
};

/// nav_msgs/Odometry as the predictor needs it: pose of base_link in odom, twist in base_link.
struct OdometrySample {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_base_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_base_rps = Eigen::Vector3d::Zero();
};

/// sensor_msgs/Imu in base_link (the IMU frame is taken to be base_link's orientation).
struct ImuSample {
  double stamp_s = 0.0;
  Eigen::Vector3d angular_base_rps = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_accel_base_mps2 = Eigen::Vector3d::Zero();
};

enum class PredictionSource : std::uint8_t { none, vision, odometry };
/// "none", "vision", "odometry".
const char* source_name(PredictionSource source);

struct Prediction {
  /// ok; degraded (vision only after odometry was lost, detail says why); not_initialised;
  /// stale (horizon or vision age beyond the bounds); invalid_input (non-finite time).
  Outcome outcome = Outcome::failure(Code::not_initialised, "no prediction made");
  PredictionSource source = PredictionSource::none;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  ///< at t_target_s; valid when usable()
  Matrix6d covariance = Matrix6d::Zero();                            ///< of T_world_camera, (rx ry rz x y z)
  double horizon_s = 0.0;                                            ///< t_target_s - newest measurement used
};

/// Counters since construction (reset() does not clear them) and the current state.
struct PredictorStatus {
  PredictionSource mode = PredictionSource::none;  ///< source of the last predict()
  bool odometry_anchored = false;                  ///< T_world_odom estimated since the last reset/jump
  std::uint64_t vision_accepted = 0;
  std::uint64_t vision_rejected_invalid = 0;
  std::uint64_t vision_rejected_order = 0;
  std::uint64_t odometry_accepted = 0;
  std::uint64_t odometry_rejected_invalid = 0;
  std::uint64_t odometry_rejected_order = 0;
  std::uint64_t odometry_rejected_clock = 0;
  std::uint64_t odometry_jumps = 0;
  std::uint64_t imu_accepted = 0;
  std::uint64_t imu_rejected_invalid = 0;
  std::uint64_t imu_rejected_order = 0;
  std::uint64_t imu_rejected_clock = 0;
  std::uint64_t imu_saturated = 0;
  std::uint64_t resets = 0;
  std::uint64_t anchors = 0;                ///< times the odometry estimator was (re-)anchored by a vision pose
  Outcome last_error = Outcome::success();  ///< the last sample rejected or flagged
};

class PosePredictor {
 public:
  /// Throws std::invalid_argument on bad settings.
  explicit PosePredictor(PredictorSettings settings);
  ~PosePredictor();
  PosePredictor(PosePredictor&&) noexcept;
  PosePredictor& operator=(PosePredictor&&) noexcept;

  const PredictorSettings& settings() const;

  /// Extrinsics base_link -> camera optical frame (identity until set). Needed by the odometry path.
  void set_T_base_camera(const Eigen::Isometry3d& T_base_camera);

  /// A vision pose stamped at exposure; it arrives after newer odometry by design. `t_now_s`
  /// (optional) rejects a stamp in the future beyond clock_tolerance_s.
  Outcome add_vision(const VisionSample& sample, double t_now_s = std::numeric_limits<double>::quiet_NaN());
  /// Non-ok: rejected (NaN, non-rigid, order, clock) or a jump (quality_gate: the sample starts a
  /// new odometry segment and the fusion waits for the next vision pose to re-anchor). `t_now_s`
  /// (optional; without it the last vision stamp is the reference) checks the clock.
  Outcome add_odometry(const OdometrySample& sample, double t_now_s = std::numeric_limits<double>::quiet_NaN());
  /// Saturation (quality_gate) and NaN/order/clock are flagged and the sample not used.
  Outcome add_imu(const ImuSample& sample, double t_now_s = std::numeric_limits<double>::quiet_NaN());

  /// T_world_camera at t_target_s (the photon time), asked at t_now_s.
  Prediction predict(double t_target_s, double t_now_s) const;
  /// The same for the projector: the result's T_world_camera member holds T_world_projector =
  /// T_world_camera * T_camera_projector, its covariance moved to the projector's origin.
  Prediction predict_projector(double t_target_s, double t_now_s, const Eigen::Isometry3d& T_camera_projector) const;

  /// Forget both estimators and the buffers (on tracking loss). Keeps T_base_camera and counters.
  void reset();
  PredictorStatus status() const;

 private:
  Outcome add_odometry_checked(const OdometrySample& sample, double t_now_s);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpar::pose_prediction
