#include <gtest/gtest.h>

#include <mpar/projection_evaluator/evaluation.hpp>
#include <mpar/sim_rig/scene.hpp>

using namespace mpar;
using namespace mpar::projection_evaluator;

namespace {

render::PinholeIntrinsics projector() {
  render::PinholeIntrinsics k;
  k.fx = k.fy = 1536.0;
  k.cx = 959.5;
  k.cy = 539.5;
  k.width = 1920;
  k.height = 1080;
  return k;
}

// A projector 1.2 m in front of the wall (world z = 0, facing +z), looking at it head-on.
Eigen::Isometry3d frontal() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // z towards -world z
  T.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  return T;
}

}  // namespace

TEST(Evaluation, PerfectEstimateLandsExactly) {
  const sim_rig::RayCaster scene(sim_rig::load_scene(std::string(MPAR_PARAMS_DIR) + "/scene_planar_wall.yaml"));
  const std::vector<Eigen::Vector3d> planned{{0.1, 0.05, 0.0}, {-0.2, 0.1, 0.0}, {0.0, 0.0, 0.0}};
  const auto errors = evaluate_points(scene, projector(), frontal(), projector(), frontal(), planned);
  ASSERT_EQ(errors.size(), 3u);
  for (const auto& e : errors) {
    ASSERT_TRUE(e.in_frame);
    ASSERT_TRUE(e.landed_world.has_value());
    EXPECT_LT(e.error_m, 1e-9);
  }
}

TEST(Evaluation, PoseErrorParallelToTheWallShowsOneToOne) {
  const sim_rig::RayCaster scene(sim_rig::load_scene(std::string(MPAR_PARAMS_DIR) + "/scene_planar_wall.yaml"));
  Eigen::Isometry3d estimated = frontal();
  estimated.translation().x() += 0.01;  // the pipeline thinks the projector is 1 cm to the right
  const auto errors = evaluate_points(scene, projector(), estimated, projector(), frontal(), {{0.0, 0.0, 0.0}});
  ASSERT_TRUE(errors[0].landed_world.has_value());
  // Content is drawn 1 cm too far left in the projector, so it lands 1 cm left of its place.
  EXPECT_NEAR(errors[0].error_m, 0.01, 1e-9);
  EXPECT_NEAR(errors[0].landed_world->x(), -0.01, 1e-9);
}

TEST(Evaluation, TablePercentiles) {
  ErrorTable t;
  for (int i = 1; i <= 100; ++i) {
    t.add("refined", "all", "all", i * 1e-3);
    t.add("refined", "distance", "100cm", i * 1e-3);
  }
  const auto s = t.summary("refined");
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->first, 50.5e-3, 1e-12);
  EXPECT_NEAR(s->second, 95.05e-3, 1e-12);
  EXPECT_FALSE(t.summary("homography").has_value());
  EXPECT_NE(t.format().find("100cm"), std::string::npos);
}
