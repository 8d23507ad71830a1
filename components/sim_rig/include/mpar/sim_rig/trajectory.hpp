// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/sim_rig/rig.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace mpar::sim_rig {

/// Pose of the trajectory's anchor frame over time; deterministic for a given seed.
class Trajectory {
 public:
  /// `settings` must be valid (RigDescription::violations() empty).
  Trajectory(const TrajectorySettings& settings, std::uint32_t seed);

  /// T_world_anchor at time t (seconds, t >= 0; negative times clamp to 0).
  Eigen::Isometry3d T_world_anchor(double t_s) const;
  /// Time until the last pose of a fixed list or sweep ends; infinity for random motion.
  double duration_s() const;
  /// The discrete poses of a fixed list or sweep (empty for random motion).
  const std::vector<Eigen::Isometry3d>& waypoints() const { return waypoints_; }

 private:
  struct Wave {
    double amplitude, frequency_hz, phase_rad;
  };
  TrajectorySettings settings_;
  std::vector<Eigen::Isometry3d> waypoints_;
  double dwell_s_ = 1.0;
  std::array<std::vector<Wave>, 6> waves_;  // x, y, z, roll, pitch, yaw
};

/// The poses of a sweep, distance-major (see SweepTrajectory).
std::vector<Eigen::Isometry3d> sweep_poses(const SweepTrajectory& sweep);

}  // namespace mpar::sim_rig
