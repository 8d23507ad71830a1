// SPDX-License-Identifier: Apache-2.0
// Tags cut by the image border, single bad corners, and the camera pose without the rig
// extrinsic, on hand-computed corner sets (pinhole projection of the shipped tag map).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mpar/planar_pose/pose_estimator.hpp"
#include "mpar/planar_pose/rig_extrinsics.hpp"
#include "synthetic_view.hpp"

namespace mpar::planar_pose {
namespace {

using testing::look_at_wall;
using testing::observe;

constexpr double kDeg = M_PI / 180.0;

struct RobustPose : ::testing::Test {
  TagMap map = load_tag_map(std::string(MPAR_PARAMS_DIR) + "/tag_map_wall.yaml");
  CameraInfo camera = testing::test_camera();
  PoseSettings settings;
  Eigen::Isometry3d truth = look_at_wall(1.2, 20 * kDeg, 0.0);
  std::mt19937 rng{21};

  double position_error_m(const PoseResult& r) const {
    return (r.T_world_camera.translation() - truth.translation()).norm();
  }
};

}  // namespace

TEST_F(RobustPose, ATagWithACornerOnTheBorderIsRejectedAndReported) {
  auto obs = observe(map, camera, truth, 0.1, rng);
  ASSERT_GE(obs.size(), 10u);
  // What libapriltag does with a tag cut by the left border: the lost corner put on the border,
  // here 5 px away from where it would be.
  obs[0].corners_px[0] = Eigen::Vector2d(0.3, obs[0].corners_px[0].y() + 5.0);
  const PoseResult r = solve_pose(map, camera, std::nullopt, obs, PoseMethod::refined, settings);
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  EXPECT_EQ(r.border_rejected_ids, std::vector<int>{obs[0].id});
  EXPECT_EQ(r.tags_used, static_cast<int>(obs.size()) - 1);
  // With the margin off the corner is used, and the robust solver still drops it.
  PoseSettings no_margin = settings;
  no_margin.border_margin_px = 0.0;
  const PoseResult kept = solve_pose(map, camera, std::nullopt, obs, PoseMethod::refined, no_margin);
  EXPECT_TRUE(kept.border_rejected_ids.empty());
  EXPECT_EQ(kept.outlier_rejected_ids, std::vector<int>{obs[0].id});
  EXPECT_EQ(kept.corners_rejected, 1);
}

TEST_F(RobustPose, OneBadCornerCostsLessWithTheRobustSolver) {
  PoseSettings plain = settings;
  plain.huber_delta_px = 0.0;
  plain.outlier_factor = 0.0;
  double worst_robust = 0.0, worst_plain = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    auto obs = observe(map, camera, truth, 0.1, rng);
    obs[static_cast<std::size_t>(trial) % obs.size()].corners_px[trial % 4] += Eigen::Vector2d(4.0, -3.0);
    const PoseResult robust = solve_pose(map, camera, std::nullopt, obs, PoseMethod::refined, settings);
    const PoseResult least_squares = solve_pose(map, camera, std::nullopt, obs, PoseMethod::refined, plain);
    ASSERT_TRUE(robust.has_pose() && least_squares.has_pose());
    EXPECT_EQ(robust.corners_rejected, 1) << robust.outcome.to_string();
    worst_robust = std::max(worst_robust, testing::wall_transfer_error_m(robust.T_world_camera, truth, camera));
    worst_plain = std::max(worst_plain, testing::wall_transfer_error_m(least_squares.T_world_camera, truth, camera));
  }
  std::printf("one corner 5 px off (0.1 px noise), worst wall error: robust %.3f mm, least squares %.3f mm\n",
              worst_robust * 1e3, worst_plain * 1e3);
  // Measured: robust 0.34 mm (the 0.1 px noise floor), least squares 1.99 mm.
  EXPECT_LT(worst_robust, 1.0e-3);
  EXPECT_GT(worst_plain, 3.0 * worst_robust);
}

TEST_F(RobustPose, CleanNoisyFramesLoseNoCorners) {
  // 0.3 px noise (more than the rendered closed loop has): the outlier test must stay quiet.
  for (double yaw_deg : {-40.0, 0.0, 35.0}) {
    truth = look_at_wall(1.0, yaw_deg * kDeg, 5 * kDeg);
    for (int trial = 0; trial < 30; ++trial) {
      const PoseResult r =
          solve_pose(map, camera, std::nullopt, observe(map, camera, truth, 0.3, rng), PoseMethod::refined, settings);
      ASSERT_TRUE(r.has_pose()) << r.outcome.to_string();
      EXPECT_EQ(r.corners_rejected, 0) << r.outcome.to_string();
    }
  }
}

TEST_F(RobustPose, WithoutTheExtrinsicTheCameraPoseAloneAndTheProjectorPoseIsNaN) {
  const auto obs = observe(map, camera, truth, 0.0, rng);
  const PoseResult r = solve_pose(map, camera, std::nullopt, obs, PoseMethod::refined, settings);
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  EXPECT_LT(position_error_m(r), 1e-6);
  EXPECT_FALSE(r.has_projector_pose);
  EXPECT_FALSE(r.T_world_projector.matrix().allFinite());

  const Eigen::Isometry3d T_camera_projector =
      load_rig_extrinsics(std::string(MPAR_PARAMS_DIR) + "/calibration/camera_projector_extrinsics.yaml")
          .T_parent_child;
  PoseEstimator estimator(map, camera, std::nullopt, settings);
  EXPECT_FALSE(estimator.has_T_camera_projector());
  EXPECT_FALSE(estimator.estimate(obs, 1.0).has_projector_pose);
  estimator.set_T_camera_projector(T_camera_projector);
  const PoseResult both = estimator.estimate(obs, 1.033);
  ASSERT_TRUE(both.has_projector_pose);
  EXPECT_LT((both.T_world_projector.matrix() - (truth * T_camera_projector).matrix()).norm(), 1e-6);
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_THROW(estimator.set_T_camera_projector(nan), std::invalid_argument);
}

TEST(PoseSettingsRobust, RejectsNegativeMarginsAndFactorsBelowOne) {
  PoseSettings s;
  s.border_margin_px = -1;
  s.huber_delta_px = std::nan("");
  s.outlier_factor = 0.5;
  s.outlier_min_px = -2;
  try {
    s.validate("x");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const char* key : {"border_margin_px = -1.0", "huber_delta_px = nan", "outlier_factor = 0.5: must be >= 1",
                            "outlier_min_px = -2.0"}) {
      EXPECT_NE(msg.find(key), std::string::npos) << key << " in " << msg;
    }
  }
}

}  // namespace mpar::planar_pose
