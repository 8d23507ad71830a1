// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/sim_rig/rig.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mpar::sim_rig {

/// Velocity of the anchor frame, both in the anchor's own axes (body frame).
struct BodyVelocity {
  Eigen::Vector3d linear_mps = Eigen::Vector3d::Zero();   ///< of the anchor origin
  Eigen::Vector3d angular_rps = Eigen::Vector3d::Zero();  ///< R_world_anchor^T * omega_world
};

/// Pose of the trajectory's anchor frame over time; deterministic for a given seed.
class Trajectory {
 public:
  /// `settings` must be valid (RigDescription::violations() empty).
  Trajectory(const TrajectorySettings& settings, std::uint32_t seed);

  /// T_world_anchor at time t (seconds, t >= 0; negative times clamp to 0).
  Eigen::Isometry3d T_world_anchor(double t_s) const;
  /// Exact (analytic) velocity of the anchor at t in its own axes. Zero for fixed and sweep (they
  /// jump between poses), zero before t = 0 and, without loop, after duration_s().
  BodyVelocity velocity(double t_s) const;
  /// |velocity(t).linear_mps|.
  double speed_mps(double t_s) const;
  /// Exact acceleration of the anchor origin at t (d/dt of its world velocity), in the anchor's
  /// axes: what an accelerometer there measures plus gravity. Zero where velocity() is.
  Eigen::Vector3d acceleration_mps2(double t_s) const;
  /// The name of the motion segment running at t ("" for the other types and after the end
  /// without loop).
  std::string phase(double t_s) const;
  /// Time until the last pose of a fixed list or sweep ends, or the last motion segment ends;
  /// infinity for random motion.
  double duration_s() const;
  /// The discrete poses of a fixed list or sweep (empty for random motion and motion).
  const std::vector<Eigen::Isometry3d>& waypoints() const { return waypoints_; }
  TrajectoryAnchor anchor() const { return settings_.anchor; }
  const TrajectorySettings& settings() const { return settings_; }

  /// One rest-to-rest stroke of a motion segment along x (m) or yaw (rad) with a trapezoidal
  /// speed profile; public for the tests.
  struct Stroke {
    double start_s = 0.0;     ///< since the segment's start
    double from = 0.0;        ///< position (m or rad) at the stroke's start
    double distance = 0.0;    ///< signed
    double peak = 0.0;        ///< peak speed (> 0)
    double accel = 0.0;       ///< > 0
    double ramp_s = 0.0;      ///< time to reach the peak
    double cruise_s = 0.0;    ///< time at the peak
    double duration_s = 0.0;  ///< ramp + cruise + ramp (+ standing time for stop_and_go)
  };
  /// A motion segment as strokes.
  struct Segment {
    MotionSegment settings;
    double start_s = 0.0;
    double duration_s = 0.0;
    Eigen::Isometry3d T_world_start = Eigen::Isometry3d::Identity();
    std::vector<Stroke> strokes;
  };
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  /// Time within the pattern (loop / hold applied); negative = after the end without loop.
  double local_time_s(double t_s) const;
  /// For motion: the segment index and the x (m) or yaw (rad) offset, its rate and its rate's rate at local time t.
  struct MotionState {
    std::size_t segment = 0;
    double q = 0.0, qd = 0.0, qdd = 0.0;
  };
  MotionState motion_state(double t_s) const;

  TrajectorySettings settings_;
  std::vector<Eigen::Isometry3d> waypoints_;
  double dwell_s_ = 1.0;
  struct Wave {
    double amplitude, frequency_hz, phase_rad;
  };
  std::array<std::vector<Wave>, 6> waves_;  // random: x, y, z, roll, pitch, yaw
  std::vector<Segment> segments_;
  double motion_duration_s_ = 0.0;
};

/// The poses of a sweep, distance-major (see SweepTrajectory).
std::vector<Eigen::Isometry3d> sweep_poses(const SweepTrajectory& sweep);

/// The strokes of one motion segment (durations resolved from duration_s or repetitions).
std::vector<Trajectory::Stroke> motion_strokes(const MotionSegment& segment);

}  // namespace mpar::sim_rig
