// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/trajectory.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mpar::sim_rig {
namespace {

TEST(Trajectory, SweepVisitsDistancesAndAnglesToTheNormal) {
  const RigDescription rig = load_rig(test::params_file("sim_rig.yaml"));
  const Trajectory traj(rig.trajectory, rig.seed);
  const SweepTrajectory& s = rig.trajectory.sweep;
  ASSERT_EQ(traj.waypoints().size(), s.distances_m.size() * s.angles_deg.size());
  EXPECT_DOUBLE_EQ(traj.duration_s(), 30.0 * s.dwell_s);
  for (std::size_t di = 0; di < s.distances_m.size(); ++di) {
    for (std::size_t ai = 0; ai < s.angles_deg.size(); ++ai) {
      const double t = (static_cast<double>(di * s.angles_deg.size() + ai) + 0.5) * s.dwell_s;
      const Eigen::Isometry3d T = traj.T_world_anchor(t);
      EXPECT_NEAR((T.translation() - s.target_m).norm(), s.distances_m[di], 1e-12);
      const Eigen::Vector3d view = T.linear().col(2);
      const double angle = std::acos(-view.dot(s.surface_normal)) * 180.0 / M_PI;
      EXPECT_NEAR(angle, std::abs(s.angles_deg[ai]), 1e-9);
      // Optical axis points at the target.
      EXPECT_NEAR((T.translation() + s.distances_m[di] * view - s.target_m).norm(), 0.0, 1e-12);
      // Sign convention: positive angles put the rig at +x (right of the target, up = +y).
      if (s.angles_deg[ai] > 0) {
        EXPECT_GT(T.translation().x(), 0.0);
      }
    }
  }
  // Loops.
  EXPECT_TRUE(traj.T_world_anchor(0.5).isApprox(traj.T_world_anchor(30.5)));
}

TEST(Trajectory, FixedPosesDwellAndHoldWithoutLoop) {
  TrajectorySettings ts;
  ts.type = TrajectoryType::fixed;
  ts.loop = false;
  ts.fixed.dwell_s = 2.0;
  for (double x : {0.0, 1.0, 2.0}) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = x;
    ts.fixed.T_world_anchor.push_back(T);
  }
  const Trajectory traj(ts, 1);
  EXPECT_EQ(traj.T_world_anchor(1.99).translation().x(), 0.0);
  EXPECT_EQ(traj.T_world_anchor(2.0).translation().x(), 1.0);
  EXPECT_EQ(traj.T_world_anchor(100.0).translation().x(), 2.0);
}

TEST(Trajectory, RandomMotionIsSeededSmoothAndBounded) {
  const RigDescription rig = load_rig(test::params_file("sim_rig.yaml"));
  TrajectorySettings ts = rig.trajectory;
  ts.type = TrajectoryType::random;
  const Trajectory a(ts, 7), b(ts, 7), c(ts, 8);
  EXPECT_TRUE(a.T_world_anchor(0.0).isApprox(ts.random.T_world_centre, 1e-12));
  double max_step_m = 0.0;
  bool differs = false;
  for (int i = 0; i < 3000; ++i) {
    const double t = 0.01 * i;
    const Eigen::Isometry3d Ta = a.T_world_anchor(t);
    EXPECT_TRUE(Ta.isApprox(b.T_world_anchor(t), 0.0)) << "same seed must give the same motion";
    differs = differs || !Ta.isApprox(c.T_world_anchor(t), 1e-9);
    const Eigen::Vector3d offset = Ta.translation() - ts.random.T_world_centre.translation();
    EXPECT_TRUE((offset.cwiseAbs().array() <= ts.random.amplitude_m.array() + 1e-12).all());
    max_step_m = std::max(max_step_m, (a.T_world_anchor(t + 0.01).translation() - Ta.translation()).norm());
  }
  EXPECT_TRUE(differs);
  // Smooth: at most amplitude * 2π / period_min per second along each axis.
  const double bound = ts.random.amplitude_m.norm() * 2.0 * M_PI / ts.random.period_min_s * 0.01;
  EXPECT_LT(max_step_m, bound);
  EXPECT_GT(max_step_m, 0.0);
}

}  // namespace
}  // namespace mpar::sim_rig
