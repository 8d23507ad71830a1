// SPDX-License-Identifier: Apache-2.0
// The calibration check on synthetic views from a known rig (the shipped calibration,
// params/calibration): the true calibration gives the noise level; a bumped rig, a projector focal
// length off by 0.5 % and a changed camera lens say recalibrate with the figure; views with too few
// points are flagged; malformed calibrations are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/testing/readme_parameters.hpp>

#include "mpar/calibration/calibration_check.hpp"
#include "mpar/calibration/calibration_files.hpp"

namespace mpar::calibration {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;
constexpr double kDeg = M_PI / 180.0;

struct Rig {
  DeviceIntrinsics camera;
  DeviceIntrinsics projector;
  Eigen::Isometry3d T_camera_projector = Eigen::Isometry3d::Identity();
};

Rig shipped_rig() {
  Rig rig;
  rig.camera = device_intrinsics_of(planar_pose::load_camera_info(kParams + "/calibration/camera.yaml"));
  rig.projector = device_intrinsics_of(planar_pose::load_camera_info(kParams + "/calibration/projector.yaml"));
  rig.T_camera_projector =
      planar_pose::load_rig_extrinsics(kParams + "/calibration/camera_projector_extrinsics.yaml").T_parent_child;
  return rig;
}

// Pinhole + plumb_bob, written out here (not cv::projectPoints, which the check itself uses); empty
// when behind the device or outside its image.
std::optional<Eigen::Vector2d> pixel_of(const DeviceIntrinsics& d, const Eigen::Vector3d& X) {
  if (!(X.z() > 0.0)) return std::nullopt;
  const double x = X.x() / X.z(), y = X.y() / X.z(), r2 = x * x + y * y;
  const auto& k = d.D;
  const double radial = 1.0 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y;
  const Eigen::Vector2d p(d.K(0, 0) * xd + d.K(0, 1) * yd + d.K(0, 2), d.K(1, 1) * yd + d.K(1, 2));
  if (p.x() < -0.5 || p.y() < -0.5 || p.x() > d.width_px - 0.5 || p.y() > d.height_px - 0.5) return std::nullopt;
  return p;
}

struct Pose {
  double z_m, rx_deg, ry_deg, rz_deg;
};

// A 13 x 9 board, 50 mm pitch, where the projector throws its image (the rig's projector points
// ~0.22 rad above the camera's axis), 0.9-1.4 m, tilted: what mpar_calibrate --check would see.
std::vector<CalibrationView> make_views(const Rig& truth, const std::vector<Pose>& poses, unsigned seed,
                                        double camera_noise_px = 0.1, double projector_noise_px = 0.2) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> camera_noise(0.0, camera_noise_px), projector_noise(0.0, projector_noise_px);
  const Eigen::Isometry3d T_projector_camera = truth.T_camera_projector.inverse();
  std::vector<CalibrationView> views;
  for (const Pose& pose : poses) {
    Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
    T_camera_board.linear() = (Eigen::AngleAxisd(pose.rz_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pose.ry_deg * kDeg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(pose.rx_deg * kDeg, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    T_camera_board.translation() = Eigen::Vector3d(0.01, 0.1 - 0.22 * pose.z_m, pose.z_m);
    CalibrationView view;
    for (int row = 0; row < 9; ++row) {
      for (int col = 0; col < 13; ++col) {
        BoardObservation o;
        o.id = row * 13 + col;
        o.board_m = Eigen::Vector3d((col - 6) * 0.05, (4 - row) * 0.05, 0.0);
        const Eigen::Vector3d X = T_camera_board * o.board_m;
        if (auto p = pixel_of(truth.camera, X))
          o.camera_px = *p + Eigen::Vector2d(camera_noise(rng), camera_noise(rng));
        if (auto p = pixel_of(truth.projector, T_projector_camera * X)) {
          o.projector_px = *p + Eigen::Vector2d(projector_noise(rng), projector_noise(rng));
        }
        if (o.camera_px || o.projector_px) view.points.push_back(o);
      }
    }
    views.push_back(view);
  }
  return views;
}

const std::vector<Pose> kPoses = {{1.0, 15, -10, 0}, {1.2, -20, 25, 5}, {0.9, 25, 15, -8}, {1.4, -10, -25, 12}};

CalibrationCheck check(const Rig& calibration, const std::vector<CalibrationView>& views,
                       const CheckSettings& settings = {}) {
  return check_calibration(calibration.camera, calibration.projector, calibration.T_camera_projector, views, settings);
}

void print(const char* label, const CalibrationCheck& c) {
  std::printf("%s: %s, camera RMS %.3f px, projector RMS %.3f px, %d views; recalibrate %d; %s\n", label,
              code_name(c.outcome.code), c.camera_rms_px, c.projector_rms_px, c.views_used, c.recalibrate,
              c.advice.c_str());
}

TEST(CalibrationCheck, TheTrueCalibrationGivesTheNoiseLevel) {
  const Rig rig = shipped_rig();
  const auto views = make_views(rig, kPoses, 5);
  const CalibrationCheck c = check(rig, views);
  print("true calibration", c);
  ASSERT_TRUE(c.outcome.ok()) << c.outcome.to_string();
  EXPECT_FALSE(c.recalibrate);
  EXPECT_EQ(c.views_used, 4);
  ASSERT_EQ(c.views.size(), 4u);
  for (const auto& v : c.views) {
    EXPECT_TRUE(v.outcome.ok()) << v.outcome.to_string();
    EXPECT_GE(v.points, 60);
    EXPECT_GE(v.projector_points, 60);
  }
  // Measured: camera 0.138 px (noise 0.1 per axis: sqrt(2) x 0.1 = 0.141 less the 6 pose degrees of
  // freedom), projector 0.289 px (sqrt(2) x 0.2 = 0.283 plus the board pose's error seen from the
  // projector). Bounds: the noise level within ~3x of the difference.
  EXPECT_NEAR(c.camera_rms_px, 0.141, 0.02);
  EXPECT_NEAR(c.projector_rms_px, 0.283, 0.05);
}

TEST(CalibrationCheck, ABumpedRigSaysRecalibrateTheProjector) {
  const Rig truth = shipped_rig();
  const auto views = make_views(truth, kPoses, 6);
  // The calibration files still hold the old rig; the projector has since turned by 0.3 deg about
  // the camera's x axis (a knock), so the files' T_camera_projector is off by that.
  Rig files = truth;
  files.T_camera_projector.linear() =
      Eigen::AngleAxisd(0.3 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix() * truth.T_camera_projector.linear();
  const CalibrationCheck c = check(files, views);
  print("rig bumped 0.3 deg", c);
  ASSERT_TRUE(c.outcome.ok());
  EXPECT_TRUE(c.recalibrate);
  EXPECT_NE(c.advice.find("projector"), std::string::npos);
  // Measured: projector 8.70 px (0.3 deg x ~1530 px/rad = 8.0 px, plus the tilt's share of the
  // board's depth), camera unchanged 0.140 px.
  EXPECT_GT(c.projector_rms_px, 6.0);
  EXPECT_LT(c.projector_rms_px, 12.0);
  EXPECT_LT(c.camera_rms_px, 0.2);

  // Smaller bumps: what the default limit (1 px) catches. Measured: 0.05 deg 1.48 px, 0.02 deg 0.65 px.
  for (const double deg : {0.02, 0.05}) {
    files.T_camera_projector.linear() =
        Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix() * truth.T_camera_projector.linear();
    const CalibrationCheck small = check(files, views);
    std::printf("rig bumped %.2f deg: projector RMS %.3f px, recalibrate %d\n", deg, small.projector_rms_px,
                small.recalibrate);
    EXPECT_EQ(small.recalibrate, deg > 0.03);
  }
}

TEST(CalibrationCheck, AProjectorFocalLengthOffByHalfAPercentSaysRecalibrate) {
  const Rig truth = shipped_rig();
  const auto views = make_views(truth, kPoses, 7);
  Rig files = truth;
  files.projector.K(0, 0) *= 1.005;
  files.projector.K(1, 1) *= 1.005;
  const CalibrationCheck c = check(files, views);
  print("projector focal +0.5 %", c);
  ASSERT_TRUE(c.outcome.ok());
  EXPECT_TRUE(c.recalibrate);
  EXPECT_NE(c.advice.find("projector"), std::string::npos);
  // Measured: projector 2.58 px (0.5 % of the points' distance from the principal point, ~500 px
  // RMS in this view set), camera 0.137 px.
  EXPECT_GT(c.projector_rms_px, 1.5);
  EXPECT_LT(c.projector_rms_px, 4.5);
  EXPECT_LT(c.camera_rms_px, 0.2);
  // Smaller focal errors against the default limit (1 px). Measured: 0.1 % 0.59 px, 0.3 % 1.57 px.
  for (const double percent : {0.1, 0.3}) {
    Rig near = truth;
    near.projector.K(0, 0) *= 1.0 + percent / 100.0;
    near.projector.K(1, 1) *= 1.0 + percent / 100.0;
    const CalibrationCheck small = check(near, views);
    std::printf("projector focal +%.1f %%: projector RMS %.3f px, recalibrate %d\n", percent, small.projector_rms_px,
                small.recalibrate);
    EXPECT_EQ(small.recalibrate, percent > 0.2);
  }
}

TEST(CalibrationCheck, AChangedCameraLensSaysRecalibrateTheCamera) {
  // The camera's lens now distorts (k1 = -0.1) while the files say none: the camera points no
  // longer fit any board pose.
  Rig truth = shipped_rig();
  truth.camera.D[0] = -0.1;
  const auto views = make_views(truth, kPoses, 8);
  Rig files = truth;
  files.camera.D[0] = 0.0;
  const CalibrationCheck c = check(files, views);
  print("camera k1 -0.1 unmodelled", c);
  ASSERT_TRUE(c.outcome.ok());
  EXPECT_TRUE(c.recalibrate);
  EXPECT_NE(c.advice.find("camera"), std::string::npos);
  // Measured: camera 0.624 px (above the 0.5 px limit: k1 = -0.1 moves the image corners by ~10 px,
  // most of which the board pose absorbs); the projector, through that pose, 5.1 px.
  EXPECT_GT(c.camera_rms_px, 0.5);
  EXPECT_LT(c.camera_rms_px, 1.9);
  EXPECT_GT(c.projector_rms_px, 1.0);
}

TEST(CalibrationCheck, ViewsWithTooFewPointsAreFlagged) {
  const Rig rig = shipped_rig();
  auto views = make_views(rig, kPoses, 9);
  // View 1: only 8 camera points left (the board mostly out of view). View 2: the projector was off
  // (no projector pixels). View 3: a NaN projector pixel.
  views[1].points.resize(8);
  for (auto& o : views[2].points) o.projector_px.reset();
  views[3].points[4].projector_px = Eigen::Vector2d(std::nan(""), 3.0);
  const CalibrationCheck c = check(rig, views);
  print("three bad views", c);
  ASSERT_TRUE(c.outcome.ok()) << c.outcome.to_string();  // min_views 1: view 0 suffices
  EXPECT_EQ(c.views_used, 1);
  EXPECT_TRUE(c.views[0].outcome.ok());
  EXPECT_EQ(c.views[1].outcome.code, Code::insufficient_data);
  EXPECT_EQ(c.views[1].points, 8);
  EXPECT_EQ(c.views[2].outcome.code, Code::insufficient_data);
  EXPECT_EQ(c.views[2].projector_points, 0);
  EXPECT_GT(c.views[2].camera_rms_px, 0.0);  // its camera figure is still reported
  EXPECT_EQ(c.views[3].outcome.code, Code::invalid_input);
  EXPECT_FALSE(c.recalibrate);
  // With two views needed there is no verdict.
  CheckSettings two;
  two.min_views = 2;
  const CalibrationCheck none = check(rig, views, two);
  EXPECT_EQ(none.outcome.code, Code::insufficient_data);
  EXPECT_FALSE(none.recalibrate);
  EXPECT_EQ(check(rig, {}).outcome.code, Code::insufficient_data);
}

TEST(CalibrationCheck, MalformedCalibrationsAreRefused) {
  const Rig rig = shipped_rig();
  const auto views = make_views(rig, kPoses, 10);
  Rig bad = rig;
  bad.projector.K(0, 0) = 0.0;
  EXPECT_EQ(check(bad, views).outcome.code, Code::invalid_input);
  bad = rig;
  bad.camera.width_px = 0;
  EXPECT_EQ(check(bad, views).outcome.code, Code::invalid_input);
  bad = rig;
  bad.camera.D[1] = std::nan("");
  EXPECT_EQ(check(bad, views).outcome.code, Code::invalid_input);
  bad = rig;
  bad.T_camera_projector.linear()(0, 1) += 0.01;  // sheared
  EXPECT_EQ(check(bad, views).outcome.code, Code::invalid_input);
  CheckSettings s;
  s.recalibrate_projector_rms_px = 0.0;
  EXPECT_THROW(check(rig, views, s), std::invalid_argument);
}

TEST(CalibrationCheck, SettingsTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "calibration_check",
                                                        params::markdown_table(check_parameters())));
  EXPECT_NO_THROW(CheckSettings{}.validate());
  CheckSettings s;
  s.min_views = 0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = CheckSettings{};
  s.min_points_per_view = 5;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = CheckSettings{};
  s.recalibrate_camera_rms_px = std::nan("");
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::calibration
