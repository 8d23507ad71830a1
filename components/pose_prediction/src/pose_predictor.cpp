// SPDX-License-Identifier: Apache-2.0
#include "mpar/pose_prediction/pose_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "geometry.hpp"

namespace mpar::pose_prediction {

using detail::Matrix6d;
using detail::Vector6d;
using Vector12d = Eigen::Matrix<double, 12, 1>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;

const char* source_name(PredictionSource source) {
  switch (source) {
    case PredictionSource::none: return "none";
    case PredictionSource::vision: return "vision";
    case PredictionSource::odometry: return "odometry";
  }
  return "?";
}

namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

Matrix6d diagonal_cov(double sigma_rot_rad, double sigma_pos_m) {
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << Eigen::Vector3d::Constant(sigma_rot_rad * sigma_rot_rad),
      Eigen::Vector3d::Constant(sigma_pos_m * sigma_pos_m);
  return c;
}

// ---- vision only: constant body twist on SE(3) ----

/// Pose of the camera in world and its body twist (angular, linear) in the camera frame.
struct CvState {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Vector3d w_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_b = Eigen::Vector3d::Zero();
};

CvState cv_motion(const CvState& x, double dt) {
  Vector6d xi;
  xi << x.w_b, x.v_b;
  CvState out = x;
  out.T = x.T * detail::se3_exp(xi * dt);
  return out;
}

CvState cv_plus(const CvState& x, const Vector12d& d) {
  CvState out;
  out.T = detail::pose_plus(x.T, d.head<6>());
  out.w_b = x.w_b + d.segment<3>(6);
  out.v_b = x.v_b + d.segment<3>(9);
  return out;
}

Vector12d cv_minus(const CvState& a, const CvState& b) {
  Vector12d d;
  d.head<6>() = detail::pose_minus(a.T, b.T);
  d.segment<3>(6) = a.w_b - b.w_b;
  d.segment<3>(9) = a.v_b - b.v_b;
  return d;
}

/// The error-state transition of cv_motion, by forward differences (the model is smooth and the
/// steps are short; 12 exponentials cost about a microsecond).
Matrix12d cv_jacobian(const CvState& x, double dt) {
  constexpr double eps = 1e-7;
  const CvState fx = cv_motion(x, dt);
  Matrix12d F;
  for (int i = 0; i < 12; ++i) {
    Vector12d d = Vector12d::Zero();
    d(i) = eps;
    F.col(i) = cv_minus(cv_motion(cv_plus(x, d), dt), fx) / eps;
  }
  return F;
}

class CvFilter {
 public:
  explicit CvFilter(const PredictorSettings& s) : s_(s) {}

  bool initialised() const { return count_ > 0; }
  int count() const { return count_; }
  double stamp_s() const { return t_s_; }

  void update(double t_s, const Eigen::Isometry3d& z, const Matrix6d& R) {
    if (count_ == 0) {
      x_ = CvState{};
      x_.T = z;
      P_.setZero();
      P_.topLeftCorner<6, 6>() = R;
      const double sw = s_.initial_angular_sigma_deg_s * kDegToRad;
      const double sv = s_.initial_speed_sigma_mps;
      P_.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() * sw * sw;
      P_.block<3, 3>(9, 9) = Eigen::Matrix3d::Identity() * sv * sv;
    } else {
      propagate(x_, P_, t_s - t_s_);
      const Vector6d r = detail::pose_minus(z, x_.T);
      const Matrix6d S = P_.topLeftCorner<6, 6>() + R;
      const Eigen::Matrix<double, 12, 6> K = P_.leftCols<6>() * S.inverse();
      x_ = cv_plus(x_, K * r);
      Matrix12d IKH = Matrix12d::Identity();
      IKH.leftCols<6>() -= K;
      P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
    }
    t_s_ = t_s;
    ++count_;
  }

  /// Pose and its 6x6 covariance at t_s.
  std::pair<Eigen::Isometry3d, Matrix6d> predict(double t_s) const {
    CvState x = x_;
    Matrix12d P = P_;
    propagate(x, P, t_s - t_s_);
    return {x.T, P.topLeftCorner<6, 6>()};
  }

  void reset() { count_ = 0; }

 private:
  void propagate(CvState& x, Matrix12d& P, double dt) const {
    if (dt == 0.0) return;
    const Matrix12d F = cv_jacobian(x, dt);
    x = cv_motion(x, dt);
    // White acceleration on the twist, integrated into the pose through A = d pose / d twist per
    // second (the discrete constant-velocity noise, rotated by the current attitude).
    const Matrix6d A = F.topRightCorner<6, 6>() / dt;
    const double qa = s_.angular_accel_noise_deg_s2 * kDegToRad;
    const double ql = s_.accel_noise_mps2;
    Matrix6d Qc = Matrix6d::Zero();
    Qc.diagonal() << Eigen::Vector3d::Constant(qa * qa), Eigen::Vector3d::Constant(ql * ql);
    const double h = std::abs(dt);
    Matrix12d Q;
    Q.topLeftCorner<6, 6>() = h * h * h / 3.0 * A * Qc * A.transpose();
    Q.topRightCorner<6, 6>() = dt * h / 2.0 * A * Qc;
    Q.bottomLeftCorner<6, 6>() = Q.topRightCorner<6, 6>().transpose();
    Q.bottomRightCorner<6, 6>() = h * Qc;
    P = F * P * F.transpose() + Q;
  }

  const PredictorSettings& s_;
  CvState x_;
  Matrix12d P_ = Matrix12d::Zero();
  double t_s_ = 0.0;
  int count_ = 0;
};

struct ResolvedVision {
  double stamp_s;
  Eigen::Isometry3d T_world_camera;
  Matrix6d covariance;
};

}  // namespace

struct PosePredictor::Impl {
  explicit Impl(PredictorSettings settings) : s(std::move(settings)), cv(s) {}

  PredictorSettings s;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  CvFilter cv;
  std::optional<double> last_vision_s;

  // Odometry fusion: the current odometry segment (no jump or gap inside), T_world_odom.
  std::deque<OdometrySample> odometry;

  // The odometry position's displacement h past the newest sample from a quadratic fitted (least
  // squares, per axis of odom) to the samples of the last accel_window_s: the robot's acceleration
  // is in it. Held at the fitted stop: a decelerating robot is not predicted to reverse. Nullopt
  // (the twist is held) with fewer than 4 samples in the window or the window off.
  std::optional<Eigen::Vector3d> fitted_displacement(double h) const {
    if (s.accel_window_s <= 0.0 || odometry.size() < 4) return std::nullopt;
    const OdometrySample& newest = odometry.back();
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, 3> b = Eigen::Matrix3d::Zero();  // column per axis
    int n = 0;
    for (auto it = odometry.rbegin(); it != odometry.rend(); ++it) {
      const double tau = it->stamp_s - newest.stamp_s;
      if (tau < -s.accel_window_s) break;
      const Eigen::Vector3d phi(1.0, tau, tau * tau);
      A += phi * phi.transpose();
      b += phi * (it->T_odom_base.translation() - newest.T_odom_base.translation()).transpose();
      ++n;
    }
    if (n < 4) return std::nullopt;
    const Eigen::Matrix3d c = A.ldlt().solve(b);  // rows: c0, c1 (velocity), c2 (half the acceleration)
    if (!c.allFinite()) return std::nullopt;
    const Eigen::Vector3d v = c.row(1).transpose();
    const Eigen::Vector3d half_a = c.row(2).transpose();
    // The fitted speed along the motion reaches zero at h_stop when decelerating.
    double h_used = h;
    const double va = v.dot(half_a);
    if (va < 0.0 && half_a.squaredNorm() > 0.0) h_used = std::min(h, -va / (2.0 * half_a.squaredNorm()));
    return Eigen::Vector3d(v * h_used + half_a * h_used * h_used);
  }
  bool odometry_seen = false;    ///< accepted since the last reset
  std::string odometry_refused;  ///< the last refusal when none was accepted since the last reset
  std::string odometry_problem;  ///< why the segment cannot be used (a jump), empty otherwise
  bool anchored = false;
  Eigen::Isometry3d T_world_odom = Eigen::Isometry3d::Identity();
  Matrix6d P_world_odom = Matrix6d::Zero();  ///< reference point: the odom origin
  double t_anchor_s = 0.0;
  std::deque<ResolvedVision> pending;  ///< vision poses newer than the newest odometry

  std::optional<ImuSample> imu;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();

  PredictorStatus status;
  mutable PredictionSource mode = PredictionSource::none;

  Outcome reject(Outcome o) {
    status.last_error = o;
    return o;
  }

  /// Random walk of T_world_odom over dt, applied at the robot's position `p_world_base` and
  /// expressed at the odom origin.
  Matrix6d drift(double dt, const Eigen::Vector3d& p_world_base) const {
    const double h = std::abs(dt);
    const double sr = s.odometry_drift_deg * kDegToRad;
    Matrix6d Q = diagonal_cov(sr, s.odometry_drift_m) * h;
    return detail::shift_reference(Q, T_world_odom.translation() - p_world_base);
  }

  /// T_odom_base at t inside the buffer, or nullopt.
  std::optional<Eigen::Isometry3d> interpolate(double t) const {
    if (odometry.empty() || t < odometry.front().stamp_s || t > odometry.back().stamp_s) return std::nullopt;
    auto it = std::lower_bound(odometry.begin(), odometry.end(), t,
                               [](const OdometrySample& o, double x) { return o.stamp_s < x; });
    if (it->stamp_s == t || it == odometry.begin()) return it->T_odom_base;
    const OdometrySample& b = *it;
    const OdometrySample& a = *(it - 1);
    return detail::se3_interpolate(a.T_odom_base, b.T_odom_base, (t - a.stamp_s) / (b.stamp_s - a.stamp_s));
  }

  void fuse(const ResolvedVision& v, const Eigen::Isometry3d& T_odom_base) {
    const Eigen::Isometry3d z = v.T_world_camera * T_base_camera.inverse() * T_odom_base.inverse();
    const Matrix6d Rz = detail::shift_reference(v.covariance, z.translation() - v.T_world_camera.translation());
    if (!anchored) {
      T_world_odom = z;
      P_world_odom = Rz;
      anchored = true;
      odometry_problem.clear();
      ++status.anchors;
    } else {
      const Eigen::Vector3d p_world_base = (T_world_odom * T_odom_base).translation();
      P_world_odom += drift(v.stamp_s - t_anchor_s, p_world_base);
      const Vector6d r = detail::pose_minus(z, T_world_odom);
      const Matrix6d K = P_world_odom * (P_world_odom + Rz).inverse();
      T_world_odom = detail::pose_plus(T_world_odom, K * r);
      const Matrix6d IK = Matrix6d::Identity() - K;
      P_world_odom = IK * P_world_odom * IK.transpose() + K * Rz * K.transpose();
    }
    t_anchor_s = v.stamp_s;
  }

  /// Fuses the pending vision poses the odometry now covers; drops those it never will.
  void process_pending() {
    while (!pending.empty()) {
      const ResolvedVision& v = pending.front();
      if (odometry.empty()) break;
      if (v.stamp_s < odometry.front().stamp_s) {  // before this segment: cannot be paired
        pending.pop_front();
        continue;
      }
      if (v.stamp_s > odometry.back().stamp_s) break;  // wait for odometry past its stamp
      fuse(v, *interpolate(v.stamp_s));
      pending.pop_front();
    }
    while (pending.size() > 64) pending.pop_front();
  }

  /// The odometry path's answer, or nullopt with `why` set.
  std::optional<Prediction> predict_odometry(double t, double t_now, std::string& why) const {
    if (!odometry_seen) {
      why = odometry_refused.empty() ? "no odometry" : "every odometry sample refused, last: " + odometry_refused;
      return std::nullopt;
    }
    if (!odometry_problem.empty()) {
      why = odometry_problem;
      return std::nullopt;
    }
    if (odometry.empty() || !anchored) {
      why = "odometry not anchored by a vision pose yet";
      return std::nullopt;
    }
    const OdometrySample& newest = odometry.back();
    if (std::abs(newest.stamp_s - t_now) > s.clock_tolerance_s) {
      why = "odometry stamp " + num(newest.stamp_s) + " s is " + num(newest.stamp_s - t_now) +
            " s from t_now: another clock (clock_tolerance_s " + num(s.clock_tolerance_s) + ")";
      return std::nullopt;
    }
    if (t_now - newest.stamp_s > s.odometry_timeout_s) {
      why = "odometry stopped: newest " + num(t_now - newest.stamp_s) + " s old > odometry_timeout_s " +
            num(s.odometry_timeout_s);
      return std::nullopt;
    }
    Prediction p;
    p.horizon_s = t - newest.stamp_s;
    if (p.horizon_s > s.max_horizon_s) {
      why = "odometry horizon " + num(p.horizon_s) + " s > max_horizon_s " + num(s.max_horizon_s);
      return std::nullopt;
    }
    Eigen::Isometry3d T_odom_base;
    double extrapolated_s = 0.0;
    if (const auto T = interpolate(t)) {
      T_odom_base = *T;
    } else if (t > newest.stamp_s) {
      Vector6d xi;
      Eigen::Vector3d w = newest.angular_base_rps;
      if (s.use_imu && imu && t_now - imu->stamp_s <= s.odometry_timeout_s) w = imu->angular_base_rps - gyro_bias;
      xi << w, newest.linear_base_mps;
      extrapolated_s = t - newest.stamp_s;
      T_odom_base = newest.T_odom_base * detail::se3_exp(xi * extrapolated_s);
      if (const auto dp = fitted_displacement(extrapolated_s))
        T_odom_base.translation() = newest.T_odom_base.translation() + *dp;
    } else {
      why = "target " + num(t) + " s before the odometry buffer (" + num(odometry.front().stamp_s) + " s)";
      return std::nullopt;
    }
    const Eigen::Isometry3d T_world_base = T_world_odom * T_odom_base;
    p.T_world_camera = T_world_base * T_base_camera;
    const Eigen::Vector3d p_wc = p.T_world_camera.translation();
    Matrix6d P = P_world_odom + drift(t - t_anchor_s, T_world_base.translation());
    p.covariance = detail::shift_reference(P, p_wc - T_world_odom.translation());
    if (extrapolated_s > 0.0) {
      // Twist held over the extrapolation: white acceleration as in the vision-only model.
      const double h3 = extrapolated_s * extrapolated_s * extrapolated_s / 3.0;
      const double qa = s.angular_accel_noise_deg_s2 * kDegToRad;
      Matrix6d Q = Matrix6d::Zero();
      Q.diagonal() << Eigen::Vector3d::Constant(qa * qa * h3),
          Eigen::Vector3d::Constant(s.accel_noise_mps2 * s.accel_noise_mps2 * h3);
      p.covariance += detail::shift_reference(Q, p_wc - T_world_base.translation());
    }
    p.source = PredictionSource::odometry;
    p.outcome = Outcome::success();
    return p;
  }
};

PosePredictor::PosePredictor(PredictorSettings settings) {
  settings.validate("pose predictor settings");
  impl_ = std::make_unique<Impl>(std::move(settings));
}
PosePredictor::~PosePredictor() = default;
PosePredictor::PosePredictor(PosePredictor&&) noexcept = default;
PosePredictor& PosePredictor::operator=(PosePredictor&&) noexcept = default;

const PredictorSettings& PosePredictor::settings() const { return impl_->s; }

void PosePredictor::set_T_base_camera(const Eigen::Isometry3d& T_base_camera) {
  if (!detail::all_finite(T_base_camera) || !detail::is_rotation(T_base_camera.linear())) {
    throw std::invalid_argument("pose predictor: T_base_camera is not a finite rigid transform");
  }
  impl_->T_base_camera = T_base_camera;
}

Outcome PosePredictor::add_vision(const VisionSample& v, double t_now_s) {
  Impl& m = *impl_;
  const std::string what = "vision pose at " + num(v.stamp_s) + " s";
  if (!std::isfinite(v.stamp_s) || !detail::all_finite(v.T_world_camera) || !v.covariance.allFinite()) {
    ++m.status.vision_rejected_invalid;
    return m.reject(Outcome::failure(Code::invalid_input, what + ": not finite (stamp, pose or covariance)"));
  }
  if (!detail::is_rotation(v.T_world_camera.linear())) {
    ++m.status.vision_rejected_invalid;
    return m.reject(Outcome::failure(Code::invalid_input, what + ": rotation not orthonormal with det +1"));
  }
  Matrix6d R = v.covariance;
  if (R.isZero(0.0)) {
    R = diagonal_cov(m.s.vision_sigma_rotation_deg * kDegToRad, m.s.vision_sigma_position_m);
  } else if ((R - R.transpose()).cwiseAbs().maxCoeff() > 1e-9 * R.cwiseAbs().maxCoeff() ||
             R.llt().info() != Eigen::Success) {
    ++m.status.vision_rejected_invalid;
    return m.reject(Outcome::failure(Code::invalid_input, what + ": covariance not symmetric positive definite"));
  }
  if (m.last_vision_s && v.stamp_s <= *m.last_vision_s) {
    ++m.status.vision_rejected_order;
    return m.reject(Outcome::failure(Code::stale, what + ": not newer than the last vision pose (" +
                                                      num(*m.last_vision_s) + " s); vision must come in stamp order"));
  }
  if (std::isfinite(t_now_s) && v.stamp_s > t_now_s + m.s.clock_tolerance_s) {
    ++m.status.vision_rejected_order;
    return m.reject(Outcome::failure(Code::stale, what + ": " + num(v.stamp_s - t_now_s) +
                                                      " s in the future of t_now (clock_tolerance_s " +
                                                      num(m.s.clock_tolerance_s) + ")"));
  }
  m.cv.update(v.stamp_s, v.T_world_camera, R);
  m.last_vision_s = v.stamp_s;
  m.pending.push_back(ResolvedVision{v.stamp_s, v.T_world_camera, R});
  m.process_pending();
  ++m.status.vision_accepted;
  return Outcome::success();
}

Outcome PosePredictor::add_odometry(const OdometrySample& o, double t_now_s) {
  Outcome result = add_odometry_checked(o, t_now_s);
  if (!result.usable() && !impl_->odometry_seen) impl_->odometry_refused = result.to_string();
  return result;
}

Outcome PosePredictor::add_odometry_checked(const OdometrySample& o, double t_now_s) {
  Impl& m = *impl_;
  const std::string what = "odometry at " + num(o.stamp_s) + " s";
  if (!std::isfinite(o.stamp_s) || !detail::all_finite(o.T_odom_base) || !o.linear_base_mps.allFinite() ||
      !o.angular_base_rps.allFinite()) {
    ++m.status.odometry_rejected_invalid;
    return m.reject(Outcome::failure(Code::invalid_input, what + ": not finite (stamp, pose or twist)"));
  }
  if (!detail::is_rotation(o.T_odom_base.linear())) {
    ++m.status.odometry_rejected_invalid;
    return m.reject(Outcome::failure(Code::invalid_input, what + ": rotation not orthonormal with det +1"));
  }
  const double ref = std::isfinite(t_now_s) ? t_now_s : (m.last_vision_s ? *m.last_vision_s : o.stamp_s);
  if (std::abs(o.stamp_s - ref) > m.s.clock_tolerance_s) {
    ++m.status.odometry_rejected_clock;
    return m.reject(Outcome::failure(Code::stale, what + ": " + num(o.stamp_s - ref) + " s from " +
                                                      (std::isfinite(t_now_s) ? "t_now" : "the last vision stamp") +
                                                      ", beyond clock_tolerance_s " + num(m.s.clock_tolerance_s) +
                                                      ": another clock"));
  }
  if (!m.odometry.empty() && o.stamp_s <= m.odometry.back().stamp_s) {
    ++m.status.odometry_rejected_order;
    return m.reject(Outcome::failure(
        Code::stale, what + ": not newer than the previous odometry (" + num(m.odometry.back().stamp_s) + " s)"));
  }
  m.odometry_seen = true;
  Outcome result = Outcome::success();
  if (!m.odometry.empty()) {
    const OdometrySample& prev = m.odometry.back();
    const double dt = o.stamp_s - prev.stamp_s;
    Vector6d xi;
    xi << 0.5 * (prev.angular_base_rps + o.angular_base_rps), 0.5 * (prev.linear_base_mps + o.linear_base_mps);
    const Eigen::Isometry3d expected = prev.T_odom_base * detail::se3_exp(xi * dt);
    const Vector6d d = detail::pose_minus(o.T_odom_base, expected);
    const double step_m = d.tail<3>().norm();
    const double step_deg = d.head<3>().norm() / kDegToRad;
    if (step_m > m.s.jump_threshold_m || step_deg > m.s.jump_threshold_deg) {
      ++m.status.odometry_jumps;
      m.odometry.clear();
      m.anchored = false;
      m.pending.clear();
      result = m.reject(Outcome::failure(
          Code::quality_gate, what + ": jump of " + num(step_m) + " m / " + num(step_deg) +
                                  " deg against twist * dt (jump_threshold_m " + num(m.s.jump_threshold_m) +
                                  ", jump_threshold_deg " + num(m.s.jump_threshold_deg) +
                                  "): new odometry segment, vision only until the next vision pose re-anchors"));
      m.odometry_problem = result.detail;
    } else if (dt > m.s.odometry_timeout_s) {
      // A gap: interpolating across it would invent the motion; the frame is still the same.
      m.odometry.clear();
    }
  }
  m.odometry.push_back(o);
  while (m.odometry.size() > static_cast<std::size_t>(m.s.buffer_length)) m.odometry.pop_front();
  m.process_pending();
  ++m.status.odometry_accepted;
  return result;
}

Outcome PosePredictor::add_imu(const ImuSample& u, double t_now_s) {
  Impl& m = *impl_;
  const std::string what = "IMU at " + num(u.stamp_s) + " s";
  if (!std::isfinite(u.stamp_s) || !u.angular_base_rps.allFinite() || !u.linear_accel_base_mps2.allFinite()) {
    ++m.status.imu_rejected_invalid;
    return m.reject(Outcome::failure(Code::invalid_input, what + ": not finite (stamp, rate or acceleration)"));
  }
  const double ref = std::isfinite(t_now_s) ? t_now_s : (m.last_vision_s ? *m.last_vision_s : u.stamp_s);
  if (std::abs(u.stamp_s - ref) > m.s.clock_tolerance_s) {
    ++m.status.imu_rejected_clock;
    return m.reject(Outcome::failure(Code::stale, what + ": " + num(u.stamp_s - ref) +
                                                      " s from the reference clock, beyond clock_tolerance_s " +
                                                      num(m.s.clock_tolerance_s) + ": another clock"));
  }
  if (m.imu && u.stamp_s <= m.imu->stamp_s) {
    ++m.status.imu_rejected_order;
    return m.reject(Outcome::failure(
        Code::stale, what + ": not newer than the previous IMU sample (" + num(m.imu->stamp_s) + " s)"));
  }
  const double gyro_max = u.angular_base_rps.cwiseAbs().maxCoeff();
  const double accel_max = u.linear_accel_base_mps2.cwiseAbs().maxCoeff();
  if (gyro_max >= m.s.gyro_saturation_deg_s * kDegToRad || accel_max >= m.s.accel_saturation_mps2) {
    ++m.status.imu_saturated;
    // The held rate must not outlive a saturated reading: the extrapolation falls back to odometry.
    m.imu.reset();
    return m.reject(Outcome::failure(Code::quality_gate,
                                     what + ": saturated (|gyro| " + num(gyro_max / kDegToRad) + " deg/s, |accel| " +
                                         num(accel_max) + " m/s^2; limits gyro_saturation_deg_s " +
                                         num(m.s.gyro_saturation_deg_s) + ", accel_saturation_mps2 " +
                                         num(m.s.accel_saturation_mps2) + "): not used"));
  }
  // The gyro bias against odometry's rate, while odometry is fresh and moving smoothly.
  if (!m.odometry.empty() && std::abs(u.stamp_s - m.odometry.back().stamp_s) <= m.s.odometry_timeout_s) {
    m.gyro_bias += m.s.gyro_bias_rate * ((u.angular_base_rps - m.odometry.back().angular_base_rps) - m.gyro_bias);
  }
  m.imu = u;
  ++m.status.imu_accepted;
  return Outcome::success();
}

Prediction PosePredictor::predict(double t_target_s, double t_now_s) const {
  const Impl& m = *impl_;
  Prediction p;
  m.mode = PredictionSource::none;
  if (!std::isfinite(t_target_s) || !std::isfinite(t_now_s)) {
    p.outcome = Outcome::failure(Code::invalid_input, "predict: t_target_s or t_now_s not finite");
    return p;
  }
  if (m.cv.count() < m.s.min_vision_samples) {
    p.outcome =
        Outcome::failure(Code::not_initialised, "vision poses since reset: " + std::to_string(m.cv.count()) +
                                                    " < min_vision_samples " + std::to_string(m.s.min_vision_samples));
    return p;
  }
  const double vision_age = t_now_s - *m.last_vision_s;
  if (vision_age > m.s.max_vision_age_s) {
    p.outcome = Outcome::failure(
        Code::stale, "last vision pose " + num(vision_age) + " s old > max_vision_age_s " + num(m.s.max_vision_age_s));
    return p;
  }
  std::string why;
  if (auto o = m.predict_odometry(t_target_s, t_now_s, why)) {
    m.mode = PredictionSource::odometry;
    return *o;
  }
  p.horizon_s = t_target_s - *m.last_vision_s;
  if (p.horizon_s > m.s.max_horizon_s) {
    p.outcome = Outcome::failure(Code::stale, "vision horizon " + num(p.horizon_s) + " s > max_horizon_s " +
                                                  num(m.s.max_horizon_s) + " (odometry: " + why + ")");
    return p;
  }
  std::tie(p.T_world_camera, p.covariance) = m.cv.predict(t_target_s);
  p.source = PredictionSource::vision;
  p.outcome = m.odometry_seen || !m.odometry_refused.empty() ? Outcome::failure(Code::degraded, "vision only: " + why)
                                                             : Outcome::success();
  m.mode = PredictionSource::vision;
  return p;
}

Prediction PosePredictor::predict_projector(double t_target_s, double t_now_s,
                                            const Eigen::Isometry3d& T_camera_projector) const {
  Prediction p = predict(t_target_s, t_now_s);
  if (!p.outcome.usable()) return p;
  const Eigen::Isometry3d T_world_projector = p.T_world_camera * T_camera_projector;
  p.covariance =
      detail::shift_reference(p.covariance, T_world_projector.translation() - p.T_world_camera.translation());
  p.T_world_camera = T_world_projector;
  return p;
}

void PosePredictor::reset() {
  Impl& m = *impl_;
  m.cv.reset();
  m.last_vision_s.reset();
  m.odometry.clear();
  m.odometry_seen = false;
  m.odometry_refused.clear();
  m.odometry_problem.clear();
  m.anchored = false;
  m.pending.clear();
  m.imu.reset();
  m.gyro_bias.setZero();
  m.mode = PredictionSource::none;
  ++m.status.resets;
}

PredictorStatus PosePredictor::status() const {
  PredictorStatus s = impl_->status;
  s.mode = impl_->mode;
  s.odometry_anchored = impl_->anchored;
  return s;
}

}  // namespace mpar::pose_prediction
