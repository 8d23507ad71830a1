// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/trajectory.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace mpar::sim_rig {

std::vector<Eigen::Isometry3d> sweep_poses(const SweepTrajectory& s) {
  std::vector<Eigen::Isometry3d> out;
  for (double d : s.distances_m) {
    for (double a : s.angles_deg) {
      const Eigen::Vector3d dir = Eigen::AngleAxisd(a * M_PI / 180.0, s.up) * s.surface_normal;
      out.push_back(render::look_at(s.target_m + d * dir, s.target_m, s.up));
    }
  }
  return out;
}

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
        const double amplitude = dof < 3 ? r.amplitude_m(dof) : r.amplitude_deg(dof - 3) * M_PI / 180.0;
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
  }
}

double Trajectory::duration_s() const {
  if (settings_.type == TrajectoryType::random) return std::numeric_limits<double>::infinity();
  return dwell_s_ * static_cast<double>(waypoints_.size());
}

Eigen::Isometry3d Trajectory::T_world_anchor(double t_s) const {
  const double t = std::max(0.0, t_s);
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
  T.linear() = c.linear() * rotation_from_rpy_deg(Eigen::Vector3d(v[3], v[4], v[5]) * 180.0 / M_PI);
  T.translation() = c.translation() + Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

}  // namespace mpar::sim_rig
