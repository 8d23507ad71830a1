// SPDX-License-Identifier: Apache-2.0
// The rig solver recovers a known rig (the shipped calibration, params/calibration) from synthetic
// correspondences: a planar board seen in varied views with Gaussian pixel noise, some points
// missing in either device. Negative controls: too few views, views that do not constrain the
// intrinsics, an iteration cap, and the joint refinement switched off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/testing/readme_parameters.hpp>

#include "mpar/calibration/rig_solver.hpp"

namespace mpar::calibration {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

struct Rig {
  planar_pose::CameraInfo camera;
  planar_pose::CameraInfo projector;
  Eigen::Isometry3d T_camera_projector;
};

Rig shipped_rig() {
  Rig rig;
  rig.camera = planar_pose::load_camera_info(kParams + "/calibration/camera.yaml");
  rig.projector = planar_pose::load_camera_info(kParams + "/calibration/projector.yaml");
  rig.T_camera_projector =
      planar_pose::load_rig_extrinsics(kParams + "/calibration/camera_projector_extrinsics.yaml").T_parent_child;
  return rig;
}

// plumb_bob as OpenCV: the reference the solver's own projection is checked against.
std::optional<Eigen::Vector2d> project(const planar_pose::CameraInfo& c, const Eigen::Vector3d& X) {
  if (!(X.z() > 0.0)) return std::nullopt;
  std::vector<double> d = c.D;
  d.resize(5, 0.0);
  const double x = X.x() / X.z(), y = X.y() / X.z(), r2 = x * x + y * y;
  const double radial = 1.0 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y;
  const Eigen::Vector2d p(c.K(0, 0) * xd + c.K(0, 2), c.K(1, 1) * yd + c.K(1, 2));
  if (p.x() < -0.5 || p.y() < -0.5 || p.x() >= c.width_px - 0.5 || p.y() >= c.height_px - 0.5) return std::nullopt;
  return p;
}

struct ViewPose {
  double z_m, dx_m, dy_m, rx_deg, ry_deg, rz_deg;
};

constexpr double kDeg = M_PI / 180.0;

// The board's centre is put where the projector throws its image (cy = 882 of 1080: upwards), at
// 0.8-1.5 m, tilted up to 40 deg about both axes and turned about its normal.
const std::vector<ViewPose> kVariedViews = {
    {0.80, 0.00, 0.00, 30, 0, 0},     {0.90, 0.05, 0.00, -30, 20, 5}, {1.00, -0.05, 0.03, 0, 40, -5},
    {1.10, 0.05, -0.03, 0, -40, 10},  {1.20, 0.00, 0.00, 35, 25, 0},  {1.30, 0.05, 0.02, -35, -25, -10},
    {1.40, -0.05, 0.00, 20, -30, 15}, {1.50, 0.00, 0.00, -20, 30, 0}, {1.00, 0.00, 0.00, 10, 10, 30},
    {1.25, 0.00, 0.00, -40, 0, -20},  {0.85, 0.00, 0.00, 0, 35, 20},  {1.45, 0.00, 0.00, 40, 0, -30},
};

struct SceneOptions {
  double camera_noise_px = 0.1;
  double projector_noise_px = 0.2;
  double missing_fraction = 0.1;  // of each device's observations, dropped at random
  unsigned seed = 13;
};

RigSolverInput make_input(const Rig& rig, const std::vector<ViewPose>& poses, const SceneOptions& options = {}) {
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> camera_noise(0.0, options.camera_noise_px);
  std::normal_distribution<double> projector_noise(0.0, options.projector_noise_px);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  RigSolverInput input;
  input.camera_width_px = rig.camera.width_px;
  input.camera_height_px = rig.camera.height_px;
  input.projector_width_px = rig.projector.width_px;
  input.projector_height_px = rig.projector.height_px;
  const Eigen::Isometry3d T_projector_camera = rig.T_camera_projector.inverse();
  for (const auto& pose : poses) {
    Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
    T_camera_board.linear() = (Eigen::AngleAxisd(pose.rz_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pose.ry_deg * kDeg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(pose.rx_deg * kDeg, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    // Centre of the projected area in the camera frame: ~0.22 rad above the projector's axis,
    // the projector ~0.1 m below the camera.
    T_camera_board.translation() = Eigen::Vector3d(0.013 + pose.dx_m, -0.223 * pose.z_m + 0.102 + pose.dy_m, pose.z_m);
    CalibrationView view;
    // 13 x 9 points, 60 mm apart (0.72 m x 0.48 m, about the tag poster), ids row-major. Near
    // views lose points outside the projector's image: partial views, as with the poster.
    for (int row = 0; row < 9; ++row) {
      for (int col = 0; col < 13; ++col) {
        BoardObservation o;
        o.id = row * 13 + col;
        o.board_m = Eigen::Vector3d((col - 6) * 0.06, (row - 4) * 0.06, 0.0);
        const Eigen::Vector3d X = T_camera_board * o.board_m;
        if (auto p = project(rig.camera, X); p && uniform(rng) >= options.missing_fraction) {
          o.camera_px = *p + Eigen::Vector2d(camera_noise(rng), camera_noise(rng));
        }
        if (auto p = project(rig.projector, T_projector_camera * X); p && uniform(rng) >= options.missing_fraction) {
          o.projector_px = *p + Eigen::Vector2d(projector_noise(rng), projector_noise(rng));
        }
        if (o.camera_px || o.projector_px) view.points.push_back(o);
      }
    }
    input.views.push_back(view);
  }
  return input;
}

struct Errors {
  double camera_f_rel, projector_f_rel;  // worst of fx, fy: |estimate - truth| / truth
  double camera_c_px, projector_c_px;    // worst of cx, cy
  double translation_mm, rotation_deg;
};

Errors errors_of(const RigCalibration& c, const Rig& rig) {
  Errors e;
  auto f_rel = [](const Eigen::Matrix3d& K, const Eigen::Matrix3d& truth) {
    return std::max(std::abs(K(0, 0) / truth(0, 0) - 1.0), std::abs(K(1, 1) / truth(1, 1) - 1.0));
  };
  auto c_px = [](const Eigen::Matrix3d& K, const Eigen::Matrix3d& truth) {
    return std::max(std::abs(K(0, 2) - truth(0, 2)), std::abs(K(1, 2) - truth(1, 2)));
  };
  e.camera_f_rel = f_rel(c.camera.K, rig.camera.K);
  e.projector_f_rel = f_rel(c.projector.K, rig.projector.K);
  e.camera_c_px = c_px(c.camera.K, rig.camera.K);
  e.projector_c_px = c_px(c.projector.K, rig.projector.K);
  e.translation_mm = 1000.0 * (c.T_camera_projector.translation() - rig.T_camera_projector.translation()).norm();
  e.rotation_deg =
      Eigen::AngleAxisd(c.T_camera_projector.linear().transpose() * rig.T_camera_projector.linear()).angle() / kDeg;
  return e;
}

void print(const char* label, const RigCalibration& c, const Errors& e) {
  std::printf(
      "%s: %s, %d iterations; f error camera %.4f %% projector %.4f %%; c error camera %.3f px projector %.3f px; "
      "T error %.4f mm %.5f deg; RMS camera %.4f px projector %.4f px; sigma fx camera %.3f px projector %.3f px, "
      "cy projector %.3f px, t %.4f %.4f %.4f mm; conditioning %.3g\n",
      label, c.outcome.to_string().c_str(), c.iterations, 100.0 * e.camera_f_rel, 100.0 * e.projector_f_rel,
      e.camera_c_px, e.projector_c_px, e.translation_mm, e.rotation_deg, c.camera_rms_px, c.projector_rms_px,
      c.camera_sigma.fx_px, c.projector_sigma.fx_px, c.projector_sigma.cy_px, 1000.0 * c.translation_sigma_m.x(),
      1000.0 * c.translation_sigma_m.y(), 1000.0 * c.translation_sigma_m.z(), c.normal_conditioning);
}

TEST(RigSolver, RecoversTheShippedRig) {
  const Rig rig = shipped_rig();
  const RigSolverInput input = make_input(rig, kVariedViews);
  const RigCalibration c = solve_rig_calibration(input, RigSolverSettings{});
  const Errors e = errors_of(c, rig);
  print("joint", c, e);
  ASSERT_EQ(c.outcome.code, Code::ok) << c.outcome.to_string();
  EXPECT_EQ(c.camera.width_px, 1280);
  EXPECT_EQ(c.projector.height_px, 1080);
  // Measured (seed 13, 12 views): f camera 0.0106 %, projector 0.0271 %; principal point camera
  // 0.085 px, projector 0.555 px; T 0.067 mm, 0.028 deg. Tolerances 3x measured, capped by the
  // issue's numbers (0.1 %, 1 px, 0.5 mm, 0.05 deg) where 3x would exceed them.
  EXPECT_LT(e.camera_f_rel, 0.0003);
  EXPECT_LT(e.projector_f_rel, 0.0008);
  EXPECT_LT(e.camera_c_px, 0.3);
  EXPECT_LT(e.projector_c_px, 1.0);
  EXPECT_LT(e.translation_mm, 0.2);
  EXPECT_LT(e.rotation_deg, 0.05);
  // The RMS of 2-D residuals with per-axis noise s is ~ s * sqrt(2) (0.141, 0.283 px); measured
  // 0.1386 and 0.2841 px.
  EXPECT_NEAR(c.camera_rms_px, 0.1 * std::sqrt(2.0), 0.01);
  EXPECT_NEAR(c.projector_rms_px, 0.2 * std::sqrt(2.0), 0.02);
  ASSERT_EQ(c.views.size(), kVariedViews.size());
  for (const auto& v : c.views) {
    EXPECT_TRUE(v.used);
    EXPECT_GT(v.camera_rms_px, 0.05);
    EXPECT_LT(v.camera_rms_px, 0.3);
    EXPECT_LT(v.projector_rms_px, 0.6);
  }
  // The reported 1-sigma uncertainties are consistent with the actual errors.
  EXPECT_GT(c.camera_sigma.fx_px, 0.0);
  EXPECT_GT(c.projector_sigma.cy_px, 0.0);
  EXPECT_LT(std::abs(c.projector.K(0, 0) - rig.projector.K(0, 0)), 5.0 * c.projector_sigma.fx_px);
  EXPECT_LT(std::abs(c.projector.K(1, 2) - rig.projector.K(1, 2)), 5.0 * c.projector_sigma.cy_px);
  EXPECT_LT(std::abs(c.camera.K(0, 0) - rig.camera.K(0, 0)), 5.0 * c.camera_sigma.fx_px);
}

TEST(RigSolver, JointRefinementMatters) {
  // One noise draw can favour either; the mean over several seeds shows what the refinement buys.
  const Rig rig = shipped_rig();
  RigSolverSettings off;
  off.joint_refinement = false;
  Errors mean_joint{}, mean_separate{};
  constexpr int kSeeds = 6;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    SceneOptions options;
    options.seed = seed;
    const RigSolverInput input = make_input(rig, kVariedViews, options);
    const RigCalibration joint = solve_rig_calibration(input, RigSolverSettings{});
    const RigCalibration separate = solve_rig_calibration(input, off);
    ASSERT_TRUE(joint.outcome.ok()) << joint.outcome.to_string();
    ASSERT_TRUE(separate.outcome.ok()) << separate.outcome.to_string();
    EXPECT_EQ(separate.iterations, 0);
    const Errors ej = errors_of(joint, rig);
    const Errors es = errors_of(separate, rig);
    print("joint", joint, ej);
    print("no joint refinement", separate, es);
    for (auto [mean, e] : {std::pair<Errors*, Errors>{&mean_joint, ej}, {&mean_separate, es}}) {
      mean->camera_f_rel += e.camera_f_rel / kSeeds;
      mean->projector_f_rel += e.projector_f_rel / kSeeds;
      mean->camera_c_px += e.camera_c_px / kSeeds;
      mean->projector_c_px += e.projector_c_px / kSeeds;
      mean->translation_mm += e.translation_mm / kSeeds;
      mean->rotation_deg += e.rotation_deg / kSeeds;
    }
  }
  std::printf(
      "mean over %d seeds, joint / separate: f camera %.4f / %.4f %%, f projector %.4f / %.4f %%, c camera %.3f / "
      "%.3f px, c projector %.3f / %.3f px, T %.4f / %.4f mm, %.5f / %.5f deg\n",
      kSeeds, 100 * mean_joint.camera_f_rel, 100 * mean_separate.camera_f_rel, 100 * mean_joint.projector_f_rel,
      100 * mean_separate.projector_f_rel, mean_joint.camera_c_px, mean_separate.camera_c_px, mean_joint.projector_c_px,
      mean_separate.projector_c_px, mean_joint.translation_mm, mean_separate.translation_mm, mean_joint.rotation_deg,
      mean_separate.rotation_deg);
  // Measured means joint / separate: T 0.139 / 0.435 mm, 0.0228 / 0.0323 deg; f projector
  // 0.0141 / 0.0174 %, camera 0.0131 / 0.0215 %.
  EXPECT_LT(mean_joint.translation_mm, 0.5 * mean_separate.translation_mm);
  EXPECT_LT(mean_joint.rotation_deg, mean_separate.rotation_deg);
  EXPECT_LT(mean_joint.projector_f_rel, mean_separate.projector_f_rel);
  EXPECT_LT(mean_joint.camera_f_rel, mean_separate.camera_f_rel);
}

TEST(RigSolver, TwoViewsAreInsufficient) {
  const Rig rig = shipped_rig();
  const RigSolverInput input = make_input(rig, {kVariedViews[0], kVariedViews[1]});
  const RigCalibration c = solve_rig_calibration(input, RigSolverSettings{});
  EXPECT_EQ(c.outcome.code, Code::insufficient_data) << c.outcome.to_string();
  // Views whose board is mostly outside the projector do not count.
  RigSolverSettings strict;
  strict.min_points_per_view = 1000;
  EXPECT_EQ(solve_rig_calibration(make_input(rig, kVariedViews), strict).outcome.code, Code::insufficient_data);
}

TEST(RigSolver, FrontoParallelViewsAtOneDistanceAreDegenerate) {
  const Rig rig = shipped_rig();
  std::vector<ViewPose> flat;
  for (double dx : {-0.1, 0.0, 0.1}) {
    for (double dy : {-0.05, 0.05}) flat.push_back({1.0, dx, dy, 0, 0, 0});
  }
  const RigCalibration c = solve_rig_calibration(make_input(rig, flat), RigSolverSettings{});
  print("fronto-parallel", c, errors_of(c, rig));
  EXPECT_EQ(c.outcome.code, Code::degenerate) << c.outcome.to_string();
}

TEST(RigSolver, IterationCapGivesNotConverged) {
  const Rig rig = shipped_rig();
  RigSolverSettings settings;
  settings.max_iterations = 1;
  const RigCalibration c = solve_rig_calibration(make_input(rig, kVariedViews), settings);
  EXPECT_EQ(c.outcome.code, Code::not_converged) << c.outcome.to_string();
  std::printf(
      "one iteration: worst focal sigma %.3f %% of the focal length\n",
      100.0 * std::max({c.camera_sigma.fx_px / c.camera.K(0, 0), c.camera_sigma.fy_px / c.camera.K(1, 1),
                        c.projector_sigma.fx_px / c.projector.K(0, 0), c.projector_sigma.fy_px / c.projector.K(1, 1)}));
}

TEST(RigSolver, BadInputIsRefused) {
  const Rig rig = shipped_rig();
  RigSolverInput input = make_input(rig, kVariedViews);
  RigSolverInput no_size = input;
  no_size.projector_width_px = 0;
  EXPECT_EQ(solve_rig_calibration(no_size, RigSolverSettings{}).outcome.code, Code::invalid_input);
  RigSolverInput not_planar = input;
  not_planar.views[3].points[5].board_m.z() = 0.01;
  EXPECT_EQ(solve_rig_calibration(not_planar, RigSolverSettings{}).outcome.code, Code::invalid_input);
  RigSolverInput nan = input;
  nan.views[2].points[0].camera_px = Eigen::Vector2d(std::nan(""), 1.0);
  EXPECT_EQ(solve_rig_calibration(nan, RigSolverSettings{}).outcome.code, Code::invalid_input);
  RigSolverSettings bad;
  bad.min_views = 1;
  EXPECT_THROW(solve_rig_calibration(input, bad), std::invalid_argument);
}

TEST(RigSolver, ReadmeTableIsTheTableAndDefaultsObeyIt) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "rig_solver",
                                                        params::markdown_table(rig_solver_parameters())));
  EXPECT_TRUE(params::violations(rig_solver_parameters(), RigSolverSettings{}).empty());
  EXPECT_NO_THROW(RigSolverSettings{}.validate());
  RigSolverSettings s;
  s.convergence_tolerance = 0.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = RigSolverSettings{};
  s.min_points_per_view = 5;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = RigSolverSettings{};
  s.max_relative_focal_sigma = std::nan("");
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::calibration
