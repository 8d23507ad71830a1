// SPDX-License-Identifier: Apache-2.0
#pragma once

// Synthetic marks for the correction tests: the sim rig (params/sim_rig.yaml's projector and
// T_camera_projector) at poses of an experiment-3-like sweep in front of a wall (the world plane
// z = 0, the rig on +z looking at it), marks planned on a grid over the projector image, drawn with
// the believed calibration and landing where the true projector's ray meets the wall, measured
// with Gaussian noise in the wall plane.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpar/projection_correction/correction.hpp"

namespace mpar::projection_correction::testing {

inline constexpr double kPi = 3.14159265358979323846;
inline double deg(double d) { return d * kPi / 180.0; }

/// The sim rig's true projector.
inline ProjectorCalibration true_projector() {
  ProjectorCalibration c;
  c.fx_px = 1536.0;
  c.fy_px = 1536.0;
  c.cx_px = 960.0;
  c.cy_px = 880.0;
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(deg(0.3), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(deg(0.8), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(deg(-2.0), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  c.T_camera_projector.linear() = R;
  c.T_camera_projector.translation() = Eigen::Vector3d(0.015, 0.10, 0.01);
  return c;
}

/// The issue's perturbation of `truth`: focal +1 %, T_camera_projector 2 mm and 0.3 deg.
inline ProjectorCalibration issue_perturbation(const ProjectorCalibration& truth) {
  Correction c;
  c.focal_x_scale = 0.01;
  c.focal_y_scale = 0.01;
  c.translation_m = Eigen::Vector3d(1.0, -1.5, 0.8).normalized() * 0.002;
  c.rotation_rad = Eigen::Vector3d(0.4, 1.0, -0.3).normalized() * deg(0.3);
  return apply_correction(truth, c);
}

/// The projector `distance_m` in front of the wall origin, turned by `angle_deg` about the wall's
/// vertical, looking at the origin; returns T_world_camera through T_camera_projector of `truth`.
inline Eigen::Isometry3d camera_pose(double distance_m, double angle_deg, const ProjectorCalibration& truth,
                                     double vertical_angle_deg = 0.0) {
  const Eigen::Vector3d eye = Eigen::AngleAxisd(deg(angle_deg), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(deg(vertical_angle_deg), Eigen::Vector3d::UnitX()) *
                              Eigen::Vector3d(0.0, 0.0, distance_m);
  const Eigen::Vector3d z = (-eye).normalized();
  const Eigen::Vector3d x = (-Eigen::Vector3d::UnitY()).cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();
  T_world_projector.linear().col(0) = x;
  T_world_projector.linear().col(1) = y;
  T_world_projector.linear().col(2) = z;
  T_world_projector.translation() = eye;
  return T_world_projector * truth.T_camera_projector.inverse();
}

/// A pose of the sweep: distance and angle.
struct SweepPose {
  double distance_m;
  double angle_deg;
};

/// Where the ray of `c` through projector pixel u meets the wall z = 0 (world), from camera pose T.
inline Eigen::Vector3d wall_point(const ProjectorCalibration& c, const Eigen::Isometry3d& T_world_camera,
                                  const Eigen::Vector2d& u) {
  const Eigen::Isometry3d T_wp = T_world_camera * c.T_camera_projector;
  const Eigen::Vector3d dir =
      T_wp.linear() * Eigen::Vector3d((u.x() - c.cx_px) / c.fx_px, (u.y() - c.cy_px) / c.fy_px, 1.0);
  const double t = -T_wp.translation().z() / dir.z();
  return T_wp.translation() + t * dir;
}

/// One frame's marks: a cols x rows grid over the projector image (10 % margin) planned on the
/// wall with `believed`, drawn with it, landed by `truth`, measured with `noise_mm` per axis.
/// `T_reported` (default: the true pose) is the camera pose the tracking reports.
inline Observation make_observation(double stamp_s, const Eigen::Isometry3d& T_world_camera,
                                    const ProjectorCalibration& believed, const ProjectorCalibration& truth,
                                    double noise_mm, std::mt19937& rng, int cols = 6, int rows = 5,
                                    const Eigen::Isometry3d* T_reported = nullptr) {
  std::normal_distribution<double> noise(0.0, noise_mm / 1000.0);
  Observation o;
  o.stamp_s = stamp_s;
  o.T_world_camera = T_reported ? *T_reported : T_world_camera;
  o.calibration = believed;
  o.surface_world.normal = Eigen::Vector3d::UnitZ();
  o.surface_world.d_m = 0.0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Eigen::Vector2d u(192.0 + 1536.0 * c / (cols - 1), 108.0 + 864.0 * r / (rows - 1));
      Mark m;
      // Planned in the frame the pipeline believes; drawn at u by construction.
      m.planned_world_m = wall_point(believed, o.T_world_camera, u);
      const Eigen::Vector3d landed = wall_point(truth, T_world_camera, u);
      m.landed_world_m = landed + Eigen::Vector3d(noise(rng), noise(rng), 0.0);
      o.marks.push_back(m);
    }
  }
  return o;
}

/// The recovered calibration's errors against the truth.
struct CalibrationError {
  double focal_percent;   ///< the larger of |fx|, |fy| relative errors
  double translation_mm;  ///< |t - t_true|
  double rotation_deg;    ///< angle of R_true^T R
  double principal_px;    ///< the larger of |cx|, |cy| errors
};

inline CalibrationError calibration_error(const ProjectorCalibration& c, const ProjectorCalibration& truth) {
  CalibrationError e;
  e.focal_percent = 100.0 * std::max(std::abs(c.fx_px / truth.fx_px - 1.0), std::abs(c.fy_px / truth.fy_px - 1.0));
  e.translation_mm = 1000.0 * (c.T_camera_projector.translation() - truth.T_camera_projector.translation()).norm();
  e.rotation_deg =
      Eigen::AngleAxisd(truth.T_camera_projector.linear().transpose() * c.T_camera_projector.linear()).angle() * 180.0 /
      kPi;
  e.principal_px = std::max(std::abs(c.cx_px - truth.cx_px), std::abs(c.cy_px - truth.cy_px));
  return e;
}

}  // namespace mpar::projection_correction::testing
