// SPDX-License-Identifier: Apache-2.0
#include "motion.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace mpar::pose_prediction::test {
namespace {

constexpr double kMs = 1e-3;
constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// Facing the wall (world -z), left = world -x, up = world y; 1.2 m from the wall.
Eigen::Isometry3d start_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  T.linear().col(1) = Eigen::Vector3d(-1, 0, 0);
  T.linear().col(2) = Eigen::Vector3d(0, 1, 0);
  T.translation() = Eigen::Vector3d(-1.5, -0.5, 1.2);
  return T;
}

/// Distance along a stop-and-go cycle: accelerate, hold, brake, stand (a = 1 m/s^2).
double stop_and_go_distance(double t, double v) {
  const double a = 1.0, ta = v / a, hold = 1.0, stand = 1.0;
  const double cycle = 2 * ta + hold + stand;
  const double per_cycle = v * ta + v * hold;  // accelerate + brake cover v*ta together
  const double n = std::floor(t / cycle);
  double u = t - n * cycle;
  double s = n * per_cycle;
  if (u < ta) return s + 0.5 * a * u * u;
  s += 0.5 * a * ta * ta;
  u -= ta;
  if (u < hold) return s + v * u;
  s += v * hold;
  u -= hold;
  if (u < ta) return s + v * u - 0.5 * a * u * u;
  return s + 0.5 * a * ta * ta;
}

Eigen::Isometry3d translate(const Eigen::Isometry3d& T, const Eigen::Vector3d& d_world) {
  Eigen::Isometry3d out = T;
  out.translation() += d_world;
  return out;
}

}  // namespace

Eigen::Isometry3d rig_T_base_camera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  T.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  T.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  T.translation() = Eigen::Vector3d(0.1, 0.0, 0.5);
  return T;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(
      std::clamp(std::ceil(q * static_cast<double>(v.size())) - 1.0, 0.0, static_cast<double>(v.size() - 1)));
  return v[i];
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

RunResult run(const RunConfig& c, const PredictorSettings& settings) {
  std::mt19937 rng(c.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto gauss3 = [&] { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)); };

  // Truth on the 1 ms grid, far enough for the last photon time.
  const long n = static_cast<long>(std::lround((c.duration_s + 1.0) / kMs));
  std::vector<Eigen::Isometry3d> T_world_base(static_cast<std::size_t>(n + 1));
  const Eigen::Isometry3d T0 = start_pose();
  Eigen::Vector3d w_random = Eigen::Vector3d::Zero(), v_random = Eigen::Vector3d::Zero();
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * kMs;
    Eigen::Isometry3d T = T0;
    switch (c.motion) {
      case Motion::lateral: T = translate(T0, Eigen::Vector3d(c.speed_mps * t, 0, 0)); break;
      case Motion::turning:
        T.linear() = T0.linear() * exp_so3(Eigen::Vector3d(0, 0, c.yaw_rate_deg_s * kDeg * t));
        break;
      case Motion::stop_and_go: T = translate(T0, Eigen::Vector3d(stop_and_go_distance(t, c.speed_mps), 0, 0)); break;
      case Motion::random:
        if (k > 0) {
          const Eigen::Isometry3d& P = T_world_base[static_cast<std::size_t>(k - 1)];
          T.linear() = P.linear() * exp_so3(w_random * kMs);
          T.translation() = P.translation() + P.linear() * v_random * kMs;
          w_random += c.random_angular_deg_s2 * kDeg * std::sqrt(kMs) * gauss3();
          v_random += c.random_accel_mps2 * std::sqrt(kMs) * gauss3();
        }
        break;
    }
    T_world_base[static_cast<std::size_t>(k)] = T;
  }
  const Eigen::Isometry3d T_base_camera = c.identity_extrinsics ? Eigen::Isometry3d::Identity() : rig_T_base_camera();
  const auto truth_camera = [&](long k) { return T_world_base[static_cast<std::size_t>(k)] * T_base_camera; };

  // Events in delivery order; within one millisecond odometry, IMU, vision, then the prediction.
  struct Event {
    long deliver_ms;
    int kind;  // 0 odometry, 1 IMU, 2 vision, 3 predict
    long stamp_ms;
  };
  std::vector<Event> events;
  const long end_ms = static_cast<long>(std::lround(c.duration_s / kMs));
  const auto add_stream = [&](double rate_hz, int kind, long delay_ms) {
    for (long i = 0;; ++i) {
      const long k = std::lround(static_cast<double>(i) / rate_hz / kMs);
      if (k > end_ms) break;
      events.push_back(Event{k + delay_ms, kind, k});
    }
  };
  if (c.odometry) add_stream(c.odometry_rate_hz, 0, 0);
  if (c.imu) add_stream(c.imu_rate_hz, 1, 0);
  add_stream(c.vision_rate_hz, 2, std::lround(c.vision_delay_s / kMs));
  add_stream(c.refresh_hz, 3, 0);
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.deliver_ms != b.deliver_ms ? a.deliver_ms < b.deliver_ms : a.kind < b.kind;
  });

  // Odometry integrates its (scaled, noisy) twist every millisecond from an offset origin.
  std::vector<OdometrySample> odometry(static_cast<std::size_t>(n));
  {
    Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
    T_odom_base.linear() = exp_so3(Eigen::Vector3d(0, 0, 10 * kDeg));
    T_odom_base.translation() = Eigen::Vector3d(0.3, -0.2, 0.0);
    for (long k = 0; k < n; ++k) {
      const Eigen::Isometry3d d =
          T_world_base[static_cast<std::size_t>(k)].inverse() * T_world_base[static_cast<std::size_t>(k + 1)];
      const Eigen::Vector3d w = log_so3(d.linear()) / kMs * (1.0 + c.odometry_scale_error);
      const Eigen::Vector3d v =
          d.translation() / kMs * (1.0 + c.odometry_scale_error) + c.odometry_twist_noise_mps * gauss3();
      OdometrySample& o = odometry[static_cast<std::size_t>(k)];
      o.stamp_s = static_cast<double>(k) * kMs;
      o.T_odom_base = T_odom_base;
      o.linear_base_mps = v;
      o.angular_base_rps = w;
      Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
      step.linear() = exp_so3(w * kMs);
      step.translation() = v * kMs;
      T_odom_base = T_odom_base * step;
    }
  }

  PosePredictor predictor(settings);
  predictor.set_T_base_camera(T_base_camera);
  RunResult out;
  for (const Event& e : events) {
    const double t_now = static_cast<double>(e.deliver_ms) * kMs;
    const double stamp = static_cast<double>(e.stamp_ms) * kMs;
    if (e.kind == 0) {
      predictor.add_odometry(odometry[static_cast<std::size_t>(e.stamp_ms)], t_now);
    } else if (e.kind == 1) {
      const std::size_t k = static_cast<std::size_t>(e.stamp_ms);
      ImuSample u;
      u.stamp_s = stamp;
      u.angular_base_rps = odometry[k].angular_base_rps / (1.0 + c.odometry_scale_error) +
                           Eigen::Vector3d::Constant(c.gyro_bias_deg_s * kDeg) + c.gyro_noise_deg_s * kDeg * gauss3();
      u.linear_accel_base_mps2 = Eigen::Vector3d(0, 0, 9.81) + 0.05 * gauss3();
      predictor.add_imu(u, t_now);
    } else if (e.kind == 2) {
      VisionSample v;
      v.stamp_s = stamp;
      const Eigen::Isometry3d T = truth_camera(e.stamp_ms);
      v.T_world_camera = T;
      v.T_world_camera.linear() = exp_so3(c.sigma_rotation_deg * kDeg * gauss3()) * T.linear();
      v.T_world_camera.translation() = T.translation() + c.sigma_position_m * gauss3();
      predictor.add_vision(v, t_now);
    } else {
      const long target_ms = e.stamp_ms + std::lround(c.horizon_s / kMs);
      const Prediction p = predictor.predict(static_cast<double>(target_ms) * kMs, t_now);
      if (t_now < c.first_prediction_s) continue;
      if (!p.outcome.usable()) {
        ++out.unusable;
        continue;
      }
      (p.source == PredictionSource::odometry ? out.from_odometry : out.from_vision)++;
      const Eigen::Isometry3d T = truth_camera(target_ms);
      Eigen::Matrix<double, 6, 1> err;
      err.head<3>() = log_so3(T.linear() * p.T_world_camera.linear().transpose());
      err.tail<3>() = T.translation() - p.T_world_camera.translation();
      out.error_mm.push_back(1e3 * err.tail<3>().norm());
      out.axis_error_mm.push_back(1e3 *
                                  (T * Eigen::Vector3d(0, 0, 1) - p.T_world_camera * Eigen::Vector3d(0, 0, 1)).norm());
      out.nees.push_back(err.dot(p.covariance.ldlt().solve(err)));
      out.t_s.push_back(static_cast<double>(target_ms) * kMs);
    }
  }
  return out;
}

}  // namespace mpar::pose_prediction::test
