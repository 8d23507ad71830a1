// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include <opencv2/imgproc.hpp>

#include "mpar/projection_render/generator.hpp"
#include "mpar/sim_rig/sim_rig.hpp"
#include "test_support.hpp"

namespace mpar::projection_render {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

sim_rig::CheckerboardItem board(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& x_axis,
                                const Eigen::Vector3d& y_axis) {
  sim_rig::CheckerboardItem b;
  b.name = name;
  b.centre_m = centre;
  b.x_axis = x_axis;
  b.y_axis = y_axis;
  b.squares = Eigen::Vector2i(6, 5);
  b.square_size_m = 0.05;
  b.margin_m = 0.03;
  b.px_per_square = 64;
  b.decal_layer = 1;
  return b;
}

// The rendered-frame check of the issue: render the corner scene (the simulator's own meshes as
// the "BIM model") from the simulator's true projector pose and intrinsics, find known texture
// features (checkerboard inner corners printed on all three planes) in the projector frame, and
// ask the simulator's ray caster where those projector pixels land.
TEST(SimGroundTruth, TexturedFeaturesLandWithin2mmOfTheirPlannedPlace) {
  sim_rig::SceneDescription scene = sim_rig::load_scene(kParams + "/scene_corner.yaml");
  scene.checkerboards.push_back(
      board("on_wall_a", {1.1, 0.0, 0.6}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()));
  scene.checkerboards.push_back(
      board("on_wall_b", {0.0, 1.1, 0.6}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()));
  scene.checkerboards.push_back(
      board("on_floor", {1.2, 0.35, 0.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()));
  sim_rig::RigDescription rig = sim_rig::load_rig(kParams + "/sim_rig.yaml");
  rig.trajectory.type = sim_rig::TrajectoryType::fixed;
  rig.trajectory.anchor = sim_rig::TrajectoryAnchor::projector;
  // The projector throws upwards (cy = 880 of 1080): aim below the middle of the content.
  rig.trajectory.fixed.T_world_anchor = {
      render::look_at({2.1, 2.1, 1.0}, {0.97, 0.97, 0.0}, Eigen::Vector3d::UnitZ()),
      render::look_at({2.4, 1.5, 1.1}, {1.18, 0.80, 0.0}, Eigen::Vector3d::UnitZ()),
  };
  rig.trajectory.fixed.dwell_s = 1.0;
  sim_rig::SimRigOptions options;
  options.render_depth = false;
  sim_rig::SimRig sim(scene, rig, options);
  const std::vector<render::Mesh> model = sim_rig::build_scene_meshes(scene);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-2.0, 2.0);
  double worst_mm = 0.0;
  double worst_px = 0.0;
  int checked = 0;
  for (const double t : {0.5, 1.5}) {
    const sim_rig::SimFrame truth = sim.step(t);
    const render::PinholeIntrinsics& k = truth.projector_intrinsics_true;
    ProjectionRenderGenerator gen(RenderGeneratorSettings{}, model, {}, k);
    projection_planar::PoseInput pose;
    pose.valid = true;
    pose.stamp_s = t;
    pose.outcome = Outcome::success();
    pose.T_world_projector = truth.T_world_projector;
    cv::Mat frame;
    const GeneratedFrame out = gen.generate(pose, t, frame);
    ASSERT_TRUE(out.content_shown()) << out.outcome.to_string();
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    for (const auto& b : scene.checkerboards) {
      const auto planned = sim_rig::checkerboard_inner_corners(b);
      std::vector<cv::Point2f> found;
      std::vector<Eigen::Vector2d> expected;
      Eigen::AlignedBox2d span;
      for (const auto& x : planned) span.extend(test::eq1(k, truth.T_world_projector, x));
      SCOPED_TRACE(b.name + " corners span " + std::to_string(span.min().x()) + ", " + std::to_string(span.min().y()) +
                   " .. " + std::to_string(span.max().x()) + ", " + std::to_string(span.max().y()));
      for (const auto& x : planned) {
        expected.push_back(test::eq1(k, truth.T_world_projector, x));
        ASSERT_GT(expected.back().x(), 10.0) << b.name;
        ASSERT_LT(expected.back().x(), k.width - 10.0) << b.name;
        ASSERT_GT(expected.back().y(), 10.0) << b.name;
        ASSERT_LT(expected.back().y(), k.height - 10.0) << b.name;
        // Start the corner search up to 2 px away: the renderer's image decides where it ends.
        found.emplace_back(static_cast<float>(expected.back().x() + offset(rng)),
                           static_cast<float>(expected.back().y() + offset(rng)));
      }
      cv::cornerSubPix(grey, found, cv::Size(6, 6), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
      for (std::size_t i = 0; i < planned.size(); ++i) {
        const Eigen::Vector2d uv(found[i].x, found[i].y);
        const auto landed = sim.projector_pixel_to_world(uv, truth);
        ASSERT_TRUE(landed.has_value()) << b.name << " corner " << i;
        const double err_mm = 1e3 * (*landed - planned[i]).norm();
        EXPECT_LE(err_mm, 2.0) << b.name << " corner " << i << " at t = " << t;
        worst_mm = std::max(worst_mm, err_mm);
        worst_px = std::max(worst_px, (uv - expected[i]).norm());
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 2 * 3 * 20);
  RecordProperty("worst_ground_truth_error_mm", std::to_string(worst_mm));
  RecordProperty("worst_pixel_error_px", std::to_string(worst_px));
  EXPECT_LE(worst_px, 0.5);
  std::cout << "ground truth: worst " << worst_mm << " mm, " << worst_px << " px over " << checked << " corners\n";
}

}  // namespace
}  // namespace mpar::projection_render
