// SPDX-License-Identifier: Apache-2.0
// Per-point error of a known projector pose offset, worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include <mpar/projection_evaluator/evaluation.hpp>
#include <mpar/sim_rig/scene.hpp>

#include "test_scenes.hpp"

using namespace mpar;
using namespace mpar::projection_evaluator;
using test::frontal;
using test::projector_intrinsics;

namespace {

// A 5 x 3 grid over the part of the wall the frontal projector at 1.2 m lights (+-0.75 m x
// +-0.42 m at 1.2 m with fx 1536 px over 1920 x 1080 px).
std::vector<Eigen::Vector3d> grid_on_wall() {
  std::vector<Eigen::Vector3d> out;
  for (double x : {-0.6, -0.3, 0.0, 0.3, 0.6}) {
    for (double y : {-0.3, 0.0, 0.3}) out.emplace_back(x, y, 0.0);
  }
  return out;
}

}  // namespace

TEST(Evaluation, PerfectEstimateLandsExactly) {
  const sim_rig::RayCaster scene(sim_rig::load_scene(std::string(MPAR_PARAMS_DIR) + "/scene_planar_wall.yaml"));
  const std::vector<Eigen::Vector3d> planned{{0.1, 0.05, 0.0}, {-0.2, 0.1, 0.0}, {0.0, 0.0, 0.0}};
  const auto errors =
      evaluate_points(scene, projector_intrinsics(), frontal(1.2), projector_intrinsics(), frontal(1.2), planned);
  ASSERT_EQ(errors.size(), 3u);
  for (const auto& e : errors) {
    ASSERT_TRUE(e.in_frame);
    ASSERT_TRUE(e.landed_world_m.has_value());
    EXPECT_LT(e.error_m, 1e-9);
  }
}

TEST(Evaluation, OneMillimetreShiftAlongTheWallIsOneMillimetreAtEveryPoint) {
  // T_est^-1 X = T_true^-1 (X - s) for a shift s of the estimate: every point is drawn where
  // X - s would be, and X - s is on the wall when s is parallel to it.
  const auto scene = test::wall();
  Eigen::Isometry3d estimated = frontal(1.2);
  estimated.translation() += Eigen::Vector3d(0.0006, 0.0008, 0.0);  // |s| = 1 mm, in the wall's plane
  const auto errors =
      evaluate_points(scene, projector_intrinsics(), estimated, projector_intrinsics(), frontal(1.2), grid_on_wall());
  ASSERT_EQ(errors.size(), 15u);
  for (const auto& e : errors) {
    ASSERT_TRUE(e.in_frame && e.visible && e.landed_world_m) << e.planned_world_m.transpose();
    EXPECT_NEAR(e.error_m, 0.001, 1e-12) << e.planned_world_m.transpose();
    EXPECT_NEAR((*e.landed_world_m - (e.planned_world_m - Eigen::Vector3d(0.0006, 0.0008, 0.0))).norm(), 0.0, 1e-12);
  }
}

TEST(Evaluation, TenthOfADegreeOfYawAtKnownDistance) {
  // Estimate = true orientation turned by d = 0.1 deg about the projector's y axis. A point at
  // world x0 on the wall, seen at theta = atan(x0 / D) from the optical axis (D = 1.2 m), is
  // drawn along theta - d, so it lands at D tan(theta - d): error x0 - D tan(theta - d).
  // On the axis: D tan(0.1 deg) = 2.0944 mm.
  const double D = 1.2, d = 0.1 * M_PI / 180.0;
  const auto scene = test::wall();
  Eigen::Isometry3d estimated = frontal(D);
  estimated.linear() = estimated.linear() * Eigen::AngleAxisd(d, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const std::vector<Eigen::Vector3d> planned{{0.0, 0.0, 0.0}, {0.3, 0.0, 0.0}, {-0.3, 0.0, 0.0}};
  const auto errors =
      evaluate_points(scene, projector_intrinsics(), estimated, projector_intrinsics(), frontal(D), planned);
  EXPECT_NEAR(errors[0].error_m, 0.0020943972, 1e-9);
  EXPECT_NEAR(errors[0].error_m, D * std::tan(d), 1e-12);
  for (std::size_t i = 1; i < 3; ++i) {
    const double x0 = planned[i].x();
    EXPECT_NEAR(errors[i].error_m, std::abs(x0 - D * std::tan(std::atan(x0 / D) - d)), 1e-12) << x0;
    EXPECT_NEAR(errors[i].landed_world_m->x(), D * std::tan(std::atan(x0 / D) - d), 1e-12) << x0;
  }
  // Off the axis the same angle costs more (about D d sec^2 theta, sec^2 theta = 1.0625):
  // 2.22433 mm at +0.3 m, 2.22627 mm at -0.3 m (the formula above evaluated by hand).
  EXPECT_NEAR(errors[1].error_m, 0.00222433, 1e-8);
  EXPECT_NEAR(errors[2].error_m, 0.00222627, 1e-8);
}

TEST(Evaluation, PointsOutsideTheImageOffTheSceneOrHiddenAreFlagged) {
  const Eigen::Vector3d occluder(0.15, 0.0, 0.6);  // on the ray from (0, 0, 1.2) to (0.3, 0, 0)
  const auto scene = test::wall(&occluder);
  const std::vector<Eigen::Vector3d> planned{
      {1.9, 0.0, 0.0},   // on the wall, but u = 959.5 + 1536 * 1.9 / 1.2 = 3391 px > 1920
      {0.3, 0.0, 0.0},   // behind the occluder
      {0.0, 0.0, 2.0}};  // behind the projector: never drawn
  const auto errors =
      evaluate_points(scene, projector_intrinsics(), frontal(1.2), projector_intrinsics(), frontal(1.2), planned);
  EXPECT_FALSE(errors[0].in_frame);
  EXPECT_NEAR(errors[0].projector_px.x(), 959.5 + 1536.0 * 1.9 / 1.2, 1e-9);
  EXPECT_TRUE(errors[0].visible);
  EXPECT_TRUE(errors[1].in_frame);
  EXPECT_FALSE(errors[1].visible);
  EXPECT_FALSE(errors[2].in_frame);
  EXPECT_FALSE(errors[2].landed_world_m.has_value());
}

TEST(Evaluation, PoseErrorParallelToTheWallShowsOneToOne) {
  const sim_rig::RayCaster scene(sim_rig::load_scene(std::string(MPAR_PARAMS_DIR) + "/scene_planar_wall.yaml"));
  Eigen::Isometry3d estimated = frontal(1.2);
  estimated.translation().x() += 0.01;  // the pipeline thinks the projector is 1 cm to the right
  const auto errors = evaluate_points(scene, projector_intrinsics(), estimated, projector_intrinsics(), frontal(1.2),
                                      {{0.0, 0.0, 0.0}});
  ASSERT_TRUE(errors[0].landed_world_m.has_value());
  // Content is drawn 1 cm too far left in the projector, so it lands 1 cm left of its place.
  EXPECT_NEAR(errors[0].error_m, 0.01, 1e-9);
  EXPECT_NEAR(errors[0].landed_world_m->x(), -0.01, 1e-9);
}
