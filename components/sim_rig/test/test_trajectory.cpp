// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/trajectory.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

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

namespace mpar::sim_rig {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// Rotation vector of R_a^T R_b (body frame of a).
Eigen::Vector3d body_rotation(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const Eigen::AngleAxisd aa(R_a.transpose() * R_b);
  return aa.angle() * aa.axis();
}

// Times (since the trajectory's start) where a motion's acceleration steps.
std::vector<double> acceleration_steps_s(const Trajectory& traj) {
  std::vector<double> out;
  for (const auto& seg : traj.segments()) {
    for (const auto& k : seg.strokes) {
      const double t0 = seg.start_s + k.start_s;
      for (double t : {t0, t0 + k.ramp_s, t0 + k.ramp_s + k.cruise_s, t0 + 2.0 * k.ramp_s + k.cruise_s}) {
        out.push_back(t);
      }
    }
  }
  return out;
}

bool near_any(double t, const std::vector<double>& times, double within_s) {
  for (double x : times) {
    if (std::abs(t - x) < within_s) return true;
  }
  return false;
}

// Analytic velocity and acceleration against central differences of the pose (h = 1 us: the
// truncation error at an acceleration step is accel * h / 4 = 2.5e-7 m/s at 1 m/s^2).
void expect_derivatives_match(const Trajectory& traj, double t_end_s, double step_s) {
  const double h = 1e-6;
  const std::vector<double> steps = acceleration_steps_s(traj);
  double worst_v = 0.0, worst_w = 0.0, worst_a = 0.0;
  for (double t = h; t < t_end_s - h; t += step_s) {
    const Eigen::Isometry3d T = traj.T_world_anchor(t), Tm = traj.T_world_anchor(t - h),
                            Tp = traj.T_world_anchor(t + h);
    const BodyVelocity v = traj.velocity(t);
    const Eigen::Vector3d fd_linear = T.linear().transpose() * (Tp.translation() - Tm.translation()) / (2.0 * h);
    const Eigen::Vector3d fd_angular = body_rotation(Tm.linear(), Tp.linear()) / (2.0 * h);
    worst_v = std::max(worst_v, (fd_linear - v.linear_mps).norm());
    worst_w = std::max(worst_w, (fd_angular - v.angular_rps).norm());
    if (near_any(t, steps, 2.0 * h)) continue;
    // d/dt of the world velocity, in anchor axes.
    const Eigen::Vector3d vw_p = traj.T_world_anchor(t + h).linear() * traj.velocity(t + h).linear_mps;
    const Eigen::Vector3d vw_m = traj.T_world_anchor(t - h).linear() * traj.velocity(t - h).linear_mps;
    const Eigen::Vector3d fd_accel = T.linear().transpose() * (vw_p - vw_m) / (2.0 * h);
    worst_a = std::max(worst_a, (fd_accel - traj.acceleration_mps2(t)).norm());
  }
  std::printf("analytic vs central difference: linear %.2g m/s, angular %.2g rad/s, acceleration %.2g m/s^2\n", worst_v,
              worst_w, worst_a);
  EXPECT_LT(worst_v, 1e-6);
  EXPECT_LT(worst_w, 1e-6);
  EXPECT_LT(worst_a, 1e-7);  // measured 1e-9 (motion), 7e-11 (random): rounding of the differences
}

TEST(MotionTrajectory, PlanarFileSegmentsKeepTheirLimits) {
  const RigDescription rig = load_rig(test::params_file("sim_rig_motion.yaml"));
  ASSERT_EQ(rig.trajectory.type, TrajectoryType::motion);
  ASSERT_EQ(rig.trajectory.anchor, TrajectoryAnchor::base);
  const Trajectory traj(rig.trajectory, rig.seed);
  ASSERT_EQ(traj.segments().size(), 4u);
  const std::vector<std::string> names{"lateral_0.25", "lateral_0.5", "turn_20", "stop_and_go"};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& seg = traj.segments()[i];
    const MotionSegment& m = seg.settings;
    EXPECT_EQ(m.name, names[i]);
    // Segments of about 6-8 s each (measured 8.2, 7.3, 6.5, 8.4 s).
    EXPECT_GT(seg.duration_s, 6.0) << m.name;
    EXPECT_LT(seg.duration_s, 9.0) << m.name;
    double peak_speed = 0.0, peak_rate = 0.0, peak_accel = 0.0, peak_offset = 0.0, peak_yaw = 0.0;
    const Eigen::Isometry3d T0 = seg.T_world_start;
    for (double t = seg.start_s + 1e-4; t < seg.start_s + seg.duration_s; t += 1e-3) {
      EXPECT_EQ(traj.phase(t), m.name);
      const BodyVelocity v = traj.velocity(t);
      const Eigen::Isometry3d T = T0.inverse() * traj.T_world_anchor(t);
      peak_speed = std::max(peak_speed, v.linear_mps.norm());
      peak_rate = std::max(peak_rate, v.angular_rps.norm());
      peak_accel = std::max(peak_accel, traj.acceleration_mps2(t).norm());
      peak_offset = std::max(peak_offset, std::abs(T.translation().x()));
      peak_yaw = std::max(peak_yaw, Eigen::AngleAxisd(T.linear()).angle());
      // Lateral and stop-and-go move along x only, the turn about z only.
      EXPECT_NEAR(T.translation().y(), 0.0, 1e-12);
      EXPECT_NEAR(T.translation().z(), 0.0, 1e-12);
      EXPECT_NEAR(v.angular_rps.x(), 0.0, 1e-12);
      EXPECT_NEAR(v.angular_rps.y(), 0.0, 1e-12);
      EXPECT_NEAR(traj.speed_mps(t), v.linear_mps.norm(), 1e-15);
    }
    switch (m.kind) {
      case MotionKind::lateral:
        EXPECT_NEAR(peak_speed, m.speed_mps, 1e-9) << m.name;
        EXPECT_NEAR(peak_accel, m.accel_mps2, 1e-9) << m.name;
        EXPECT_NEAR(peak_offset, 0.5 * m.travel_m, 1e-6) << m.name;
        EXPECT_EQ(peak_rate, 0.0);
        break;
      case MotionKind::turn:
        EXPECT_NEAR(peak_rate * kRadToDeg, m.yaw_rate_deg_s, 1e-9);
        EXPECT_NEAR(peak_yaw * kRadToDeg, m.yaw_span_deg, 1e-3);
        EXPECT_EQ(peak_speed, 0.0);
        break;
      case MotionKind::stop_and_go: {
        EXPECT_NEAR(peak_speed, m.speed_mps, 1e-9);
        EXPECT_NEAR(peak_accel, m.accel_mps2, 1e-9);
        // Each drive: 0.5 s ramps, cruise_s at speed, then stop_s standing (speed 0).
        ASSERT_EQ(seg.strokes.size(), static_cast<std::size_t>(m.repetitions));
        for (const auto& k : seg.strokes) {
          const double drive_s = 2.0 * m.speed_mps / m.accel_mps2 + m.cruise_s;
          EXPECT_NEAR(k.duration_s, drive_s + m.stop_s, 1e-12);
          for (double tau = drive_s + 1e-3; tau < k.duration_s; tau += 0.05) {
            EXPECT_EQ(traj.speed_mps(seg.start_s + k.start_s + tau), 0.0);
          }
        }
        EXPECT_NEAR(peak_offset, m.speed_mps * m.speed_mps / m.accel_mps2 + m.speed_mps * m.cruise_s, 1e-6);
        break;
      }
    }
  }
  EXPECT_EQ(traj.phase(traj.duration_s() + 1.0), "");  // no loop: held after the end
  EXPECT_EQ(traj.speed_mps(traj.duration_s() + 1.0), 0.0);
  expect_derivatives_match(traj, traj.duration_s(), 7.3e-4);
}

TEST(MotionTrajectory, SegmentsJoinWithContinuousPoseAndVelocity) {
  const RigDescription rig = load_rig(test::params_file("sim_rig_motion.yaml"));
  const Trajectory traj(rig.trajectory, rig.seed);
  std::vector<double> joins{0.0};
  for (const auto& s : traj.segments()) joins.push_back(s.start_s + s.duration_s);
  for (double t : joins) {
    const double e = 1e-9;
    const Eigen::Isometry3d a = traj.T_world_anchor(t - e), b = traj.T_world_anchor(t + e);
    EXPECT_LT((a.translation() - b.translation()).norm(), 1e-8) << t;
    EXPECT_LT(body_rotation(a.linear(), b.linear()).norm(), 1e-8) << t;
    // Every segment starts and ends at rest.
    EXPECT_LT(traj.speed_mps(t - e) + traj.speed_mps(t + e), 1e-8) << t;
    EXPECT_LT(traj.velocity(t - e).angular_rps.norm() + traj.velocity(t + e).angular_rps.norm(), 1e-8) << t;
  }
  // Everything returns to the start: the motion ends where it began.
  EXPECT_TRUE(traj.T_world_anchor(traj.duration_s()).isApprox(rig.trajectory.motion.T_world_start, 1e-12));
}

TEST(MotionTrajectory, SegmentsSurviveTheTablesColumns) {
  const RigDescription rig = load_rig(test::params_file("sim_rig_motion.yaml"));
  TrajectorySettings back;
  back.type = TrajectoryType::motion;
  back.anchor = TrajectoryAnchor::base;
  back.loop = false;
  std::size_t columns = 0;
  for (const auto& f : trajectory_parameters()) {
    if (f.name.rfind("motion.", 0) != 0) continue;
    f.set(back, f.get(rig.trajectory));
    ++columns;
  }
  EXPECT_EQ(columns, 13u);
  EXPECT_TRUE(back.violations("").empty());
  const Trajectory a(rig.trajectory, rig.seed), b(back, rig.seed);
  ASSERT_DOUBLE_EQ(a.duration_s(), b.duration_s());
  for (double t = 0.0; t < a.duration_s(); t += 0.1) {
    EXPECT_TRUE(a.T_world_anchor(t).isApprox(b.T_world_anchor(t), 1e-12)) << t;
    EXPECT_EQ(a.phase(t), b.phase(t));
  }
  const auto& kind = *params::find(trajectory_parameters(), "motion.segments.kind");
  EXPECT_THROW(kind.set(back, params::Value(std::vector<std::string>{"lateral", "hop"})), std::invalid_argument);
  EXPECT_EQ(back.motion.segments.size(), 4u);  // a refused column changes nothing
  // The cross-field rules of the motion block.
  TrajectorySettings empty;
  empty.type = TrajectoryType::motion;
  EXPECT_EQ(empty.violations(""), std::vector<std::string>{"motion.segments: needs at least one segment"});
}

TEST(MotionTrajectory, DurationPicksTheClosestRepetitionCount) {
  MotionSegment m;
  m.kind = MotionKind::lateral;
  m.name = "lateral";
  m.speed_mps = 0.5;
  m.accel_mps2 = 1.0;
  m.travel_m = 0.6;
  // Half strokes 1.1 s, full strokes 1.7 s: 2.2 + 1.7 k.
  auto total = [](const std::vector<Trajectory::Stroke>& strokes) {
    double t = 0.0;
    for (const auto& k : strokes) t += k.duration_s;
    return t;
  };
  m.duration_s = 7.0;
  EXPECT_NEAR(total(motion_strokes(m)), 7.3, 1e-12);
  m.duration_s = 6.3;
  EXPECT_NEAR(total(motion_strokes(m)), 5.6, 1e-12);
  m.duration_s = 0.1;
  EXPECT_NEAR(total(motion_strokes(m)), 2.2, 1e-12);
  m.kind = MotionKind::stop_and_go;
  m.cruise_s = 0.3;
  m.stop_s = 0.8;  // 2.1 s per drive
  m.duration_s = 8.0;
  EXPECT_EQ(motion_strokes(m).size(), 4u);
  m.duration_s = 0.1;
  EXPECT_EQ(motion_strokes(m).size(), 1u);
}

TEST(MotionTrajectory, RandomMotionVelocityIsItsDerivative) {
  const RigDescription rig = load_rig(test::params_file("sim_rig.yaml"));
  TrajectorySettings ts = rig.trajectory;
  ts.type = TrajectoryType::random;
  const Trajectory traj(ts, 3);
  expect_derivatives_match(traj, 20.0, 0.0137);
  EXPECT_GT(traj.speed_mps(1.0), 0.0);
  EXPECT_EQ(traj.phase(1.0), "");
}

// Every tag corner of the scene's tags at `distance`: inside the true camera image with a margin
// at every 20 ms of the motion.
void expect_tags_in_view(const std::string& rig_file, const std::vector<Eigen::Vector3d>& corners_world,
                         const Eigen::Vector3d& wall_normal, double wall_offset_m) {
  const RigDescription rig = load_rig(test::params_file(rig_file));
  const Trajectory traj(rig.trajectory, rig.seed);
  const render::PinholeIntrinsics& k = rig.truth.rgb_camera;
  const double margin_px = 8.0;
  double min_u = 1e9, max_u = -1e9, min_v = 1e9, max_v = -1e9, min_d = 1e9, max_d = -1e9;
  for (double t = 0.0; t <= traj.duration_s(); t += 0.02) {
    const Eigen::Isometry3d T_world_camera = T_world_camera_of_anchor(rig, traj.T_world_anchor(t));
    const double d = wall_normal.dot(T_world_camera.translation()) - wall_offset_m;
    min_d = std::min(min_d, d);
    max_d = std::max(max_d, d);
    for (const Eigen::Vector3d& X : corners_world) {
      const Eigen::Vector3d x = T_world_camera.inverse() * X;
      ASSERT_GT(x.z(), 0.1) << rig_file << " t " << t;
      const double u = k.fx * x.x() / x.z() + k.cx, v = k.fy * x.y() / x.z() + k.cy;
      min_u = std::min(min_u, u);
      max_u = std::max(max_u, u);
      min_v = std::min(min_v, v);
      max_v = std::max(max_v, v);
    }
  }
  EXPECT_GE(min_u, margin_px) << rig_file;
  EXPECT_LE(max_u, k.width - 1 - margin_px) << rig_file;
  EXPECT_GE(min_v, margin_px) << rig_file;
  EXPECT_LE(max_v, k.height - 1 - margin_px) << rig_file;
  // Camera 1.0-1.2 m from the tags' wall.
  EXPECT_GE(min_d, 0.95) << rig_file;
  EXPECT_LE(max_d, 1.2) << rig_file;
  std::printf("%s: tag corners u %.0f..%.0f px, v %.0f..%.0f px; camera %.3f..%.3f m from the wall\n", rig_file.c_str(),
              min_u, max_u, min_v, max_v, min_d, max_d);
}

TEST(MotionTrajectory, TagsStayInViewThroughoutBothMotionRigs) {
  std::vector<Eigen::Vector3d> planar;
  const SceneDescription wall = load_scene(test::params_file("scene_planar_wall.yaml"));
  for (const auto& [id, corners] : tag_map(wall)) {
    for (const auto& c : corners) planar.push_back(c);
  }
  ASSERT_EQ(planar.size(), 56u);
  expect_tags_in_view("sim_rig_motion.yaml", planar, Eigen::Vector3d::UnitZ(), 0.0);
  std::vector<Eigen::Vector3d> corner;
  const SceneDescription room = load_scene(test::params_file("scene_corner.yaml"));
  for (const auto& [id, corners] : tag_map(room)) {
    for (const auto& c : corners) corner.push_back(c);
  }
  ASSERT_EQ(corner.size(), 4u);
  expect_tags_in_view("sim_rig_corner_motion.yaml", corner, Eigen::Vector3d::UnitY(), 0.0);
}

}  // namespace
}  // namespace mpar::sim_rig
