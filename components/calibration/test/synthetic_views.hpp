// SPDX-License-Identifier: Apache-2.0
#pragma once

// Synthetic board views for the coverage and report tests: a pinhole camera and projector with the
// sizes and about the intrinsics of MPAR's rig (params/calibration), a 13 x 9 board of points 60 mm
// apart at a given pose, projected into both (points outside an image are missing). Header-only,
// inline, so both test files share it without another source file in the test target.

#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "mpar/calibration/rig_solver.hpp"

namespace mpar::calibration::testing {

struct SyntheticRig {
  DeviceIntrinsics camera;
  DeviceIntrinsics projector;
  Eigen::Isometry3d T_camera_projector = Eigen::Isometry3d::Identity();  ///< projector frame -> camera frame
};

inline DeviceIntrinsics pinhole(int w, int h, double fx, double fy, double cx, double cy) {
  DeviceIntrinsics d;
  d.width_px = w;
  d.height_px = h;
  d.K << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return d;
}

/// About the shipped calibration: camera 1280 x 720 at 606 px, projector 1920 x 1080 at 1531 px
/// throwing its image upwards (cy 882), 0.1 m below the camera, turned by about a degree.
inline SyntheticRig synthetic_rig() {
  SyntheticRig rig;
  rig.camera = pinhole(1280, 720, 606.1, 605.5, 639.4, 366.8);
  rig.projector = pinhole(1920, 1080, 1531.0, 1532.0, 958.5, 882.0);
  rig.T_camera_projector.linear() =
      (Eigen::AngleAxisd(0.005, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.014, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(-0.031, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  rig.T_camera_projector.translation() = Eigen::Vector3d(0.013, 0.102, 0.010);
  return rig;
}

/// Pinhole with plumb_bob distortion; nothing when behind the device or outside its image.
inline std::optional<Eigen::Vector2d> project(const DeviceIntrinsics& d, const Eigen::Vector3d& X) {
  if (!(X.z() > 0.0)) return std::nullopt;
  const double x = X.x() / X.z(), y = X.y() / X.z(), r2 = x * x + y * y;
  const double radial = 1.0 + d.D[0] * r2 + d.D[1] * r2 * r2 + d.D[4] * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * d.D[2] * x * y + d.D[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d.D[2] * (r2 + 2.0 * y * y) + 2.0 * d.D[3] * x * y;
  const Eigen::Vector2d p(d.K(0, 0) * xd + d.K(0, 2), d.K(1, 1) * yd + d.K(1, 2));
  if (p.x() < -0.5 || p.y() < -0.5 || p.x() >= d.width_px - 0.5 || p.y() >= d.height_px - 0.5) return std::nullopt;
  return p;
}

/// The board pose in the camera frame: turned rz about its normal, then ry about the vertical
/// and rx about the horizontal axis (deg); its centre at (x, y, z) m in the camera frame.
inline Eigen::Isometry3d board_pose(double x_m, double y_m, double z_m, double rx_deg, double ry_deg,
                                    double rz_deg = 0.0) {
  constexpr double kDeg = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(ry_deg * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx_deg * kDeg, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(rz_deg * kDeg, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return T;
}

/// Where the projector's image centre is at depth z in the camera frame (the board is put there
/// for views that must be seen by both devices).
inline Eigen::Vector3d projected_centre(const SyntheticRig& rig, double z_m) {
  const Eigen::Vector3d ray =
      rig.projector.K.inverse() * Eigen::Vector3d(rig.projector.width_px / 2.0, rig.projector.height_px / 2.0, 1.0);
  const Eigen::Vector3d origin = rig.T_camera_projector.translation();
  const Eigen::Vector3d dir = rig.T_camera_projector.linear() * ray;
  return origin + dir * ((z_m - origin.z()) / dir.z());
}

struct Noise {
  double camera_px = 0.0;
  double projector_px = 0.0;
  double missing_fraction = 0.0;
  std::mt19937* rng = nullptr;  ///< needed when any of the above is non-zero
};

/// The 13 x 9 board (60 mm pitch, ids row-major) at T_camera_board seen by both devices.
inline CalibrationView board_view(const SyntheticRig& rig, const Eigen::Isometry3d& T_camera_board,
                                  const Noise& noise = {}) {
  std::normal_distribution<double> camera_noise(0.0, noise.camera_px > 0.0 ? noise.camera_px : 1.0);
  std::normal_distribution<double> projector_noise(0.0, noise.projector_px > 0.0 ? noise.projector_px : 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto keep = [&] { return noise.missing_fraction <= 0.0 || uniform(*noise.rng) >= noise.missing_fraction; };
  const Eigen::Isometry3d T_projector_camera = rig.T_camera_projector.inverse();
  CalibrationView view;
  for (int row = 0; row < 9; ++row) {
    for (int col = 0; col < 13; ++col) {
      BoardObservation o;
      o.id = row * 13 + col;
      o.board_m = Eigen::Vector3d((col - 6) * 0.06, (row - 4) * 0.06, 0.0);
      const Eigen::Vector3d X = T_camera_board * o.board_m;
      if (auto p = project(rig.camera, X); p && keep()) {
        o.camera_px = *p;
        if (noise.camera_px > 0.0) *o.camera_px += Eigen::Vector2d(camera_noise(*noise.rng), camera_noise(*noise.rng));
      }
      if (auto p = project(rig.projector, T_projector_camera * X); p && keep()) {
        o.projector_px = *p;
        if (noise.projector_px > 0.0) {
          *o.projector_px += Eigen::Vector2d(projector_noise(*noise.rng), projector_noise(*noise.rng));
        }
      }
      if (o.camera_px || o.projector_px) view.points.push_back(o);
    }
  }
  return view;
}

}  // namespace mpar::calibration::testing
