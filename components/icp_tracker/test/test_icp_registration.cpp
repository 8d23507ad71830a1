// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <mpar/icp_tracker/icp_registration.hpp>
#include <mpar/icp_tracker/icp_settings.hpp>

#include "test_support.hpp"

namespace mpar::icp {
namespace {

// Corner scene (floor + two walls + boxes + cylinders), frames rendered once for the suite.
class CornerRegistration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new sim_rig::SceneDescription(sim_rig::load_scene(test::params_file("scene_corner.yaml")));
    model_ = new test::ModelCloud(test::sample_scene(*scene_, 0.006));
    const std::vector<Eigen::Isometry3d> views{test::corner_view(), test::corner_view(-0.3, 0.2, 0.1)};
    clean_ = new std::vector<test::Frame>(test::render_frames(*scene_, views, false));
    noisy_ = new std::vector<test::Frame>(test::render_frames(*scene_, views, true));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete model_;
    delete clean_;
    delete noisy_;
  }

  static RegistrationSettings init_settings() { return IcpSettings{}.initialisation; }

  static sim_rig::SceneDescription* scene_;
  static test::ModelCloud* model_;
  static std::vector<test::Frame>* clean_;
  static std::vector<test::Frame>* noisy_;
};
sim_rig::SceneDescription* CornerRegistration::scene_ = nullptr;
test::ModelCloud* CornerRegistration::model_ = nullptr;
std::vector<test::Frame>* CornerRegistration::clean_ = nullptr;
std::vector<test::Frame>* CornerRegistration::noisy_ = nullptr;

struct Errors {
  double max_t_m = 0.0, max_r_deg = 0.0;
};

Errors align_perturbed(const IcpRegistration& reg, const std::vector<test::Frame>& frames, double dt_m, double dr_deg,
                       int trials, const char* label) {
  Errors e;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (int k = 0; k < trials; ++k) {
      const Eigen::Isometry3d guess =
          test::perturbed(frames[f].T_world_depth, dt_m, dr_deg, static_cast<unsigned>(100 * f + k));
      const IcpResult r = reg.align(frames[f].points_depth, guess);
      EXPECT_TRUE(r.outcome.ok()) << label << " frame " << f << " trial " << k << ": " << r.outcome.to_string();
      const double et = translation_distance_m(r.T_world_depth, frames[f].T_world_depth);
      const double er = rotation_angle_deg(r.T_world_depth, frames[f].T_world_depth);
      std::printf(
          "%s frame %zu trial %d: error %.3f mm %.4f deg, rmse %.2f mm, inliers %.3f, %d it, %d pts, "
          "eig ratio %.4f, %.1f ms\n",
          label, f, k, et * 1e3, er, r.rmse_m * 1e3, r.inlier_ratio, r.iterations, r.source_points_used,
          r.eigenvalue_ratio, r.timings.total_ms);
      e.max_t_m = std::max(e.max_t_m, et);
      e.max_r_deg = std::max(e.max_r_deg, er);
    }
  }
  return e;
}

TEST_F(CornerRegistration, ConvergesFrom3cm3degWithoutNoise) {
  IcpRegistration reg(init_settings());
  reg.set_target(model_->points, model_->normals);
  const Errors e = align_perturbed(reg, *clean_, 0.03, 3.0, 4, "clean");
  EXPECT_LT(e.max_t_m, 1e-3);
  EXPECT_LT(e.max_r_deg, 0.1);
}

TEST_F(CornerRegistration, ConvergesFrom3cm3degWithKinectNoise) {
  IcpRegistration reg(init_settings());
  reg.set_target(model_->points, model_->normals);
  const Errors e = align_perturbed(reg, *noisy_, 0.03, 3.0, 4, "noisy");
  EXPECT_LT(e.max_t_m, 1.5e-3);
  EXPECT_LT(e.max_r_deg, 0.1);
}

TEST_F(CornerRegistration, CornerIsWellConditionedAndHasACovariance) {
  IcpRegistration reg(init_settings());
  reg.set_target(model_->points, model_->normals);
  const IcpResult r = reg.align(noisy_->front().points_depth, noisy_->front().T_world_depth);
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  EXPECT_FALSE(r.degenerate);
  EXPECT_GT(r.eigenvalue_ratio, 10.0 * init_settings().min_eigenvalue_ratio);
  // Translation standard deviations from the covariance: positive and sub-millimetre.
  for (int i = 3; i < 6; ++i) {
    EXPECT_GT(r.covariance(i, i), 0.0);
    EXPECT_LT(std::sqrt(r.covariance(i, i)), 1e-3);
  }
}

TEST_F(CornerRegistration, PclKdTreeFlannGivesTheSameResult) {
  RegistrationSettings s = init_settings();
  IcpRegistration nano(s);
  nano.set_target(model_->points, model_->normals);
  s.neighbour_search = NeighbourSearch::pcl_kdtree_flann;
  IcpRegistration flann(s);
  flann.set_target(model_->points, model_->normals);
  const auto& f = noisy_->front();
  const Eigen::Isometry3d guess = test::perturbed(f.T_world_depth, 0.02, 2.0, 3);
  const IcpResult a = nano.align(f.points_depth, guess);
  const IcpResult b = flann.align(f.points_depth, guess);
  ASSERT_TRUE(a.outcome.ok() && b.outcome.ok()) << a.outcome.to_string() << " / " << b.outcome.to_string();
  EXPECT_LT(translation_distance_m(a.T_world_depth, b.T_world_depth), 1e-4);
  EXPECT_LT(rotation_angle_deg(a.T_world_depth, b.T_world_depth), 0.01);
  std::printf("solve: nanoflann %.1f ms, pcl KdTreeFLANN %.1f ms\n", a.timings.solve_ms, b.timings.solve_ms);
}

TEST_F(CornerRegistration, GicpOptionConverges) {
  RegistrationSettings s = init_settings();
  s.method = IcpMethod::gicp;
  IcpRegistration reg(s);
  reg.set_target(model_->points, model_->normals);
  const Errors e = align_perturbed(reg, *noisy_, 0.02, 2.0, 1, "gicp");
  EXPECT_LT(e.max_t_m, 3e-3);
  EXPECT_LT(e.max_r_deg, 0.2);
}

TEST_F(CornerRegistration, FullCloudBaselineConverges) {
  // Every 8th point keeps the test short; the benchmark runs it on the full cloud.
  const auto& f = noisy_->front();
  std::vector<Eigen::Vector3f> quarter;
  for (std::size_t i = 0; i < f.points_depth.size(); i += 8) quarter.push_back(f.points_depth[i]);
  const IcpResult r = full_cloud_icp_baseline(quarter, model_->points, test::perturbed(f.T_world_depth, 0.01, 0.5, 4));
  EXPECT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  EXPECT_LT(translation_distance_m(r.T_world_depth, f.T_world_depth), 5e-3);
  EXPECT_LT(rotation_angle_deg(r.T_world_depth, f.T_world_depth), 0.3);
  std::printf("baseline on %d points: %d iterations, %.0f ms\n", r.source_points_used, r.iterations,
              r.timings.solve_ms);
  EXPECT_EQ(full_cloud_icp_baseline({}, model_->points, f.T_world_depth).outcome.code, Code::invalid_input);
}

TEST_F(CornerRegistration, BadInputComesBackAsFailureNotThrow) {
  IcpRegistration reg(init_settings());
  reg.set_target(model_->points, model_->normals);
  const auto& f = clean_->front();
  const IcpResult empty = reg.align({}, f.T_world_depth);
  EXPECT_EQ(empty.outcome.code, Code::invalid_input) << empty.outcome.to_string();
  const std::vector<Eigen::Vector3f> all_nan(5000, Eigen::Vector3f::Constant(std::nanf("")));
  const IcpResult nan_cloud = reg.align(all_nan, f.T_world_depth);
  EXPECT_EQ(nan_cloud.outcome.code, Code::insufficient_data) << nan_cloud.outcome.to_string();
  EXPECT_EQ(nan_cloud.source_points_used, 0);
  Eigen::Isometry3d nan_guess = f.T_world_depth;
  nan_guess.translation().x() = std::nan("");
  const IcpResult g = reg.align(f.points_depth, nan_guess);
  EXPECT_EQ(g.outcome.code, Code::invalid_input) << g.outcome.to_string();
  RegistrationSettings bad = init_settings();
  bad.stages[0].max_iterations = 0;
  const IcpResult b = reg.align(f.points_depth, f.T_world_depth, bad);
  EXPECT_EQ(b.outcome.code, Code::invalid_input) << b.outcome.to_string();
}

TEST_F(CornerRegistration, GuessFarOffIsReportedNotAccepted) {
  // 40 cm / 25° off: beyond what initialisation may correct; it must not claim success.
  IcpRegistration reg(init_settings());
  reg.set_target(model_->points, model_->normals);
  const auto& f = noisy_->front();
  const IcpResult r = reg.align(f.points_depth, test::perturbed(f.T_world_depth, 0.4, 25.0, 9));
  const bool close = translation_distance_m(r.T_world_depth, f.T_world_depth) < 5e-3;
  EXPECT_TRUE(!r.outcome.ok() || close) << "accepted a wrong pose";
  if (!r.outcome.ok()) std::printf("far guess: %s\n", r.outcome.to_string().c_str());
}

// One wall alone leaves in-plane translation and rotation about its normal unconstrained.
TEST(SinglePlane, IsDetectedAsDegenerate) {
  sim_rig::SceneDescription scene;
  scene.name = "single_wall";
  sim_rig::PlaneItem wall;
  wall.name = "wall";
  wall.size_m = {6.0, 6.0};
  scene.planes.push_back(wall);
  const test::ModelCloud model = test::sample_scene(scene, 0.01);
  const auto frames = test::render_frames(scene, {render::look_at({0.2, 0.1, 1.6}, {0, 0, 0}, {0, 1, 0})}, true);
  IcpRegistration reg(IcpSettings{}.tracking);
  reg.set_target(model.points, model.normals);
  const IcpResult r = reg.align(frames[0].points_depth, test::perturbed(frames[0].T_world_depth, 0.01, 0.5, 1));
  EXPECT_EQ(r.outcome.code, Code::degenerate) << r.outcome.to_string();
  EXPECT_TRUE(r.degenerate);
  EXPECT_LT(r.eigenvalue_ratio, 1e-4);
  // The weakest motion lies in the wall plane (no component along the normal z).
  EXPECT_LT(std::abs(r.weakest_direction(5)), 0.2) << r.weakest_direction.transpose();
  std::printf("single plane: eigenvalue ratio %.2e, outcome: %s\n", r.eigenvalue_ratio, r.outcome.to_string().c_str());
}

}  // namespace
}  // namespace mpar::icp
