// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/trajectory.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace mpar::sim_rig {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// A rest-to-rest stroke over `distance` (signed) with the trapezoidal profile peak / accel; a
// stroke shorter than peak^2 / accel is triangular (validation keeps the shipped kinds trapezoidal).
Trajectory::Stroke make_stroke(double start_s, double from, double distance, double peak, double accel,
                               double stand_s) {
  Trajectory::Stroke s;
  s.start_s = start_s;
  s.from = from;
  s.distance = distance;
  s.accel = accel;
  const double d = std::abs(distance);
  if (d >= peak * peak / accel) {
    s.peak = peak;
    s.ramp_s = peak / accel;
    s.cruise_s = (d - peak * peak / accel) / peak;
  } else {
    s.peak = std::sqrt(d * accel);
    s.ramp_s = s.peak / accel;
    s.cruise_s = 0.0;
  }
  s.duration_s = 2.0 * s.ramp_s + s.cruise_s + stand_s;
  return s;
}

double stroke_time_s(double distance, double peak, double accel) {
  return make_stroke(0.0, 0.0, distance, peak, accel, 0.0).duration_s;
}

// Position, rate and rate of rate of a stroke `tau` seconds after its start (standing after the end).
void evaluate(const Trajectory::Stroke& s, double tau, double& q, double& qd, double& qdd) {
  const double sign = s.distance < 0.0 ? -1.0 : 1.0;
  const double d = std::abs(s.distance);
  const double r = s.ramp_s, c = s.cruise_s;
  double p = 0.0, v = 0.0, a = 0.0;
  if (tau <= 0.0) {
    p = 0.0;
  } else if (tau < r) {
    p = 0.5 * s.accel * tau * tau;
    v = s.accel * tau;
    a = s.accel;
  } else if (tau < r + c) {
    p = 0.5 * s.accel * r * r + s.peak * (tau - r);
    v = s.peak;
  } else if (tau < 2.0 * r + c) {
    const double u = 2.0 * r + c - tau;
    p = d - 0.5 * s.accel * u * u;
    v = s.accel * u;
    a = -s.accel;
  } else {
    p = d;
  }
  q = s.from + sign * p;
  qd = sign * v;
  qdd = sign * a;
}

// Back and forth over +-half about 0: half out, `full` strokes of 2 half alternating, half back.
std::vector<Trajectory::Stroke> swing(double half, int full, double peak, double accel) {
  std::vector<Trajectory::Stroke> out;
  double t = 0.0, at = 0.0;
  auto add = [&](double distance) {
    out.push_back(make_stroke(t, at, distance, peak, accel, 0.0));
    t += out.back().duration_s;
    at += distance;
  };
  add(half);
  double direction = -1.0;
  for (int i = 0; i < full; ++i, direction = -direction) add(direction * 2.0 * half);
  add(-at);  // back to the start from +-half
  return out;
}

// The count whose total time base + count * each is closest to want_s (ties: the lower count).
int closest_count(double want_s, double base_s, double each_s, int minimum) {
  const double n = std::floor((want_s - base_s) / each_s);
  int best = std::max(minimum, static_cast<int>(n));
  const double err_best = std::abs(base_s + best * each_s - want_s);
  const double err_next = std::abs(base_s + (best + 1) * each_s - want_s);
  if (err_next < err_best) ++best;
  return best;
}

}  // namespace

std::vector<Trajectory::Stroke> motion_strokes(const MotionSegment& m) {
  switch (m.kind) {
    case MotionKind::lateral:
    case MotionKind::turn: {
      const bool lateral = m.kind == MotionKind::lateral;
      const double half = lateral ? 0.5 * m.travel_m : m.yaw_span_deg * kDegToRad;
      const double peak = lateral ? m.speed_mps : m.yaw_rate_deg_s * kDegToRad;
      const double accel = lateral ? m.accel_mps2 : m.yaw_accel_deg_s2 * kDegToRad;
      int full = m.repetitions;
      if (m.duration_s > 0.0) {
        full = closest_count(m.duration_s, 2.0 * stroke_time_s(half, peak, accel),
                             stroke_time_s(2.0 * half, peak, accel), 0);
      }
      return swing(half, full, peak, accel);
    }
    case MotionKind::stop_and_go: {
      const double distance = m.speed_mps * m.speed_mps / m.accel_mps2 + m.speed_mps * m.cruise_s;
      const double each_s = stroke_time_s(distance, m.speed_mps, m.accel_mps2) + m.stop_s;
      const int n = m.duration_s > 0.0 ? closest_count(m.duration_s, 0.0, each_s, 1) : m.repetitions;
      std::vector<Trajectory::Stroke> out;
      double t = 0.0, at = 0.0;
      for (int i = 0; i < n; ++i) {
        const double signed_distance = i % 2 == 0 ? distance : -distance;
        out.push_back(make_stroke(t, at, signed_distance, m.speed_mps, m.accel_mps2, m.stop_s));
        t += out.back().duration_s;
        at += signed_distance;
      }
      return out;
    }
  }
  return {};
}

std::vector<Eigen::Isometry3d> sweep_poses(const SweepTrajectory& s) {
  std::vector<Eigen::Isometry3d> out;
  for (double d : s.distances_m) {
    for (double a : s.angles_deg) {
      const Eigen::Vector3d dir = Eigen::AngleAxisd(a * kDegToRad, s.up) * s.surface_normal;
      out.push_back(render::look_at(s.target_m + d * dir, s.target_m, s.up));
    }
  }
  return out;
}

namespace {

// The anchor's offset from the segment's start pose for x (m) or yaw (rad) q.
Eigen::Isometry3d segment_offset(MotionKind kind, double q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (kind == MotionKind::turn) {
    T.linear() = Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  } else {
    T.translation().x() = q;
  }
  return T;
}

}  // namespace

Trajectory::Trajectory(const TrajectorySettings& settings, std::uint32_t seed) : settings_(settings) {
  switch (settings.type) {
    case TrajectoryType::fixed:
      waypoints_ = settings.fixed.T_world_anchor;
      dwell_s_ = settings.fixed.dwell_s;
      break;
    case TrajectoryType::sweep:
      waypoints_ = sweep_poses(settings.sweep);
      dwell_s_ = settings.sweep.dwell_s;
      break;
    case TrajectoryType::random: {
      // Its own stream (derived from the rig seed) so noise settings never change the motion.
      std::mt19937 rng(seed ^ 0x7a3c5e1bU);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      const RandomTrajectory& r = settings.random;
      for (int dof = 0; dof < 6; ++dof) {
        const double amplitude = dof < 3 ? r.amplitude_m(dof) : r.amplitude_deg(dof - 3) * kDegToRad;
        std::vector<double> weights(static_cast<std::size_t>(r.components));
        double sum = 0.0;
        for (double& w : weights) sum += (w = 0.2 + unit(rng));
        for (double w : weights) {
          const double period = r.period_min_s + (r.period_max_s - r.period_min_s) * unit(rng);
          // Half weights: sin(.) - sin(phase) spans up to 2, so the sum stays within the amplitude.
          waves_[static_cast<std::size_t>(dof)].push_back(
              {0.5 * amplitude * w / sum, 1.0 / period, 2.0 * M_PI * unit(rng)});
        }
      }
      break;
    }
    case TrajectoryType::motion: {
      Eigen::Isometry3d T_start = settings.motion.T_world_start;
      double t = 0.0;
      for (const MotionSegment& m : settings_.motion.segments) {
        Segment s;
        s.settings = m;
        s.start_s = t;
        s.T_world_start = T_start;
        s.strokes = motion_strokes(m);
        double q_end = 0.0;
        for (const Stroke& k : s.strokes) {
          s.duration_s += k.duration_s;
          q_end = k.from + k.distance;
        }
        t += s.duration_s;
        T_start = T_start * segment_offset(m.kind, q_end);
        segments_.push_back(std::move(s));
      }
      motion_duration_s_ = t;
      break;
    }
  }
}

double Trajectory::duration_s() const {
  if (settings_.type == TrajectoryType::random) return std::numeric_limits<double>::infinity();
  if (settings_.type == TrajectoryType::motion) return motion_duration_s_;
  return dwell_s_ * static_cast<double>(waypoints_.size());
}

double Trajectory::local_time_s(double t_s) const {
  const double t = std::max(0.0, t_s);
  const double total = motion_duration_s_;
  if (t <= total || total <= 0.0) return t;
  return settings_.loop ? std::fmod(t, total) : -1.0;
}

Trajectory::MotionState Trajectory::motion_state(double t_s) const {
  MotionState out;
  double t = local_time_s(t_s);
  if (t < 0.0) {  // held after the end: the last segment's final state, at rest
    out.segment = segments_.size() - 1;
    t = motion_duration_s_;
  } else {
    while (out.segment + 1 < segments_.size() && t >= segments_[out.segment + 1].start_s) ++out.segment;
  }
  const Segment& s = segments_[out.segment];
  const double tau = t - s.start_s;
  std::size_t k = 0;
  while (k + 1 < s.strokes.size() && tau >= s.strokes[k + 1].start_s) ++k;
  evaluate(s.strokes[k], tau - s.strokes[k].start_s, out.q, out.qd, out.qdd);
  return out;
}

Eigen::Isometry3d Trajectory::T_world_anchor(double t_s) const {
  const double t = std::max(0.0, t_s);
  if (settings_.type == TrajectoryType::motion) {
    const MotionState m = motion_state(t);
    const Segment& s = segments_[m.segment];
    return s.T_world_start * segment_offset(s.settings.kind, m.q);
  }
  if (settings_.type != TrajectoryType::random) {
    auto index = static_cast<std::size_t>(std::floor(t / dwell_s_));
    index = settings_.loop ? index % waypoints_.size() : std::min(index, waypoints_.size() - 1);
    return waypoints_[index];
  }
  double v[6];
  for (std::size_t dof = 0; dof < 6; ++dof) {
    v[dof] = 0.0;
    // Subtracting the value at t = 0 makes the motion start exactly at the centre pose.
    for (const Wave& w : waves_[dof]) {
      v[dof] += w.amplitude * (std::sin(2.0 * M_PI * w.frequency_hz * t + w.phase_rad) - std::sin(w.phase_rad));
    }
  }
  const Eigen::Isometry3d& c = settings_.random.T_world_centre;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = c.linear() * rotation_from_rpy_deg(Eigen::Vector3d(v[3], v[4], v[5]) / kDegToRad);
  T.translation() = c.translation() + Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

BodyVelocity Trajectory::velocity(double t_s) const {
  BodyVelocity out;
  if (t_s < 0.0) return out;
  if (settings_.type == TrajectoryType::motion) {
    const MotionState m = motion_state(t_s);
    if (segments_[m.segment].settings.kind == MotionKind::turn) {
      out.angular_rps.z() = m.qd;
    } else {
      out.linear_mps.x() = m.qd;
    }
    return out;
  }
  if (settings_.type != TrajectoryType::random) return out;
  double p[6], d[6];
  for (std::size_t dof = 0; dof < 6; ++dof) {
    p[dof] = d[dof] = 0.0;
    for (const Wave& w : waves_[dof]) {
      const double omega = 2.0 * M_PI * w.frequency_hz;
      p[dof] += w.amplitude * (std::sin(omega * t_s + w.phase_rad) - std::sin(w.phase_rad));
      d[dof] += w.amplitude * omega * std::cos(omega * t_s + w.phase_rad);
    }
  }
  // R = C Rz(yaw) Ry(pitch) Rx(roll): body rate = Rx^T Ry^T ez yaw' + Rx^T ey pitch' + ex roll'.
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(p[3], Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(p[4], Eigen::Vector3d::UnitY()).toRotationMatrix();
  out.angular_rps = Rx.transpose() * Ry.transpose() * Eigen::Vector3d::UnitZ() * d[5] +
                    Rx.transpose() * Eigen::Vector3d::UnitY() * d[4] + Eigen::Vector3d::UnitX() * d[3];
  const Eigen::Matrix3d R = T_world_anchor(t_s).linear();
  out.linear_mps = R.transpose() * Eigen::Vector3d(d[0], d[1], d[2]);
  return out;
}

double Trajectory::speed_mps(double t_s) const { return velocity(t_s).linear_mps.norm(); }

Eigen::Vector3d Trajectory::acceleration_mps2(double t_s) const {
  if (t_s < 0.0) return Eigen::Vector3d::Zero();
  if (settings_.type == TrajectoryType::motion) {
    const MotionState m = motion_state(t_s);
    if (segments_[m.segment].settings.kind == MotionKind::turn) return Eigen::Vector3d::Zero();
    return Eigen::Vector3d(m.qdd, 0.0, 0.0);
  }
  if (settings_.type != TrajectoryType::random) return Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (int dof = 0; dof < 3; ++dof) {
    for (const Wave& w : waves_[static_cast<std::size_t>(dof)]) {
      const double omega = 2.0 * M_PI * w.frequency_hz;
      a(dof) -= w.amplitude * omega * omega * std::sin(omega * t_s + w.phase_rad);
    }
  }
  return T_world_anchor(t_s).linear().transpose() * a;
}

std::string Trajectory::phase(double t_s) const {
  if (settings_.type != TrajectoryType::motion || segments_.empty()) return "";
  if (local_time_s(t_s) < 0.0) return "";
  return segments_[motion_state(t_s).segment].settings.name;
}

}  // namespace mpar::sim_rig
