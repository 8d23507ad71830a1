// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mpar/planar_pose/pose_estimator.hpp"
#include "mpar/planar_pose/rig_extrinsics.hpp"
#include "synthetic_view.hpp"

namespace mpar::planar_pose {
namespace {

using testing::look_at_wall;
using testing::observe;
using testing::rotation_error_rad;

const std::string kParams = MPAR_PARAMS_DIR;

struct Fixture : ::testing::Test {
  TagMap map = load_tag_map(kParams + "/tag_map_wall.yaml");
  CameraInfo camera = testing::test_camera();
  Eigen::Isometry3d T_camera_projector =
      load_rig_extrinsics(kParams + "/calibration/camera_projector_extrinsics.yaml").T_parent_child;
  PoseSettings settings;
};

constexpr double kDeg = M_PI / 180.0;

}  // namespace

using PlanarPose = Fixture;

TEST_F(PlanarPose, NoiseFreeBothMethodsExact) {
  std::mt19937 rng(1);
  for (double distance : {0.9, 1.2, 1.4}) {
    for (double yaw_deg : {-40.0, -20.0, 0.0, 25.0, 40.0}) {
      const Eigen::Isometry3d truth = look_at_wall(distance, yaw_deg * kDeg, 8.0 * kDeg, Eigen::Vector3d(0.05, 0.0, 0));
      const auto obs = observe(map, camera, truth, 0.0, rng);
      ASSERT_GE(obs.size(), 4u) << distance << " " << yaw_deg;
      for (PoseMethod method : {PoseMethod::homography, PoseMethod::refined}) {
        const PoseResult r = solve_pose(map, camera, T_camera_projector, obs, method, settings);
        ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
        EXPECT_EQ(r.method, method);
        EXPECT_LT((r.T_world_camera.translation() - truth.translation()).norm(), 1e-6)
            << to_string(method) << " d=" << distance << " yaw=" << yaw_deg;
        EXPECT_LT(rotation_error_rad(r.T_world_camera, truth), 1e-6) << to_string(method);
        EXPECT_LT((r.T_world_projector.matrix() - (truth * T_camera_projector).matrix()).norm(), 1e-6);
        EXPECT_LT(r.rms_px, 1e-4);
        EXPECT_EQ(r.tags_used, static_cast<int>(obs.size()));
        EXPECT_EQ(r.corners_used, 4 * r.tags_used);
      }
    }
  }
}

TEST_F(PlanarPose, AllFourteenTagsAt1p2mGive56Corners) {
  std::mt19937 rng(2);
  const auto obs = observe(map, camera, look_at_wall(1.2, 0.0, 0.0), 0.0, rng);
  ASSERT_EQ(obs.size(), 14u);
  const PoseResult r = solve_pose(map, camera, T_camera_projector, obs, PoseMethod::homography, settings);
  EXPECT_EQ(r.corners_used, 56);
  EXPECT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
}

TEST_F(PlanarPose, NoisyCornersAt1p2mWithin2mm) {
  // 0.3 px Gaussian noise on every corner, 1.2 m, frontal and oblique; fixed seed.
  std::mt19937 rng(12345);
  for (PoseMethod method : {PoseMethod::homography, PoseMethod::refined}) {
    std::vector<double> position_m, rotation_rad, wall_m;
    for (double yaw_deg : {-30.0, 0.0, 30.0}) {
      const Eigen::Isometry3d truth = look_at_wall(1.2, yaw_deg * kDeg, 0.0);
      for (int trial = 0; trial < 40; ++trial) {
        const auto obs = observe(map, camera, truth, 0.3, rng);
        const PoseResult r = solve_pose(map, camera, T_camera_projector, obs, method, settings);
        ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
        position_m.push_back((r.T_world_camera.translation() - truth.translation()).norm());
        rotation_rad.push_back(rotation_error_rad(r.T_world_camera, truth));
        wall_m.push_back(testing::wall_transfer_error_m(r.T_world_camera, truth, camera));
        // 2D RMS of N(0, 0.3) per axis is 0.3 * sqrt(2) less the 6 fitted degrees of freedom.
        EXPECT_GT(r.rms_px, 0.3);
        EXPECT_LT(r.rms_px, 0.6);
      }
    }
    const auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    const double worst_wall = *std::max_element(wall_m.begin(), wall_m.end());
    const double worst_position = *std::max_element(position_m.begin(), position_m.end());
    std::printf(
        "[ info ] %-10s camera position median %.3f mm max %.3f mm, rotation median %.3f mrad, "
        "wall transfer median %.3f mm max %.3f mm (120 frames, 0.3 px)\n",
        to_string(method), 1e3 * median(position_m), 1e3 * worst_position, 1e3 * median(rotation_rad),
        1e3 * median(wall_m), 1e3 * worst_wall);
    // The camera position itself trades off against rotation (lateral shift + tilt keep the
    // wall image), so it gets the 2 mm bound on the median; the quantity projection accuracy
    // depends on, the wall transfer error, gets it on the worst frame.
    EXPECT_LT(median(position_m), 2e-3) << to_string(method);
    EXPECT_LT(worst_wall, 2e-3) << to_string(method);
    EXPECT_LT(worst_position, 8e-3) << to_string(method);
  }
}

TEST_F(PlanarPose, DistortedCornersAreUndistortedFirst) {
  camera.D = {-0.12, 0.05, 0.0005, -0.0003, 0.0};
  std::mt19937 rng(4);
  const Eigen::Isometry3d truth = look_at_wall(1.1, 20 * kDeg, -5 * kDeg);
  const auto obs = observe(map, camera, truth, 0.0, rng);
  for (PoseMethod method : {PoseMethod::homography, PoseMethod::refined}) {
    const PoseResult r = solve_pose(map, camera, T_camera_projector, obs, method, settings);
    ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
    EXPECT_LT((r.T_world_camera.translation() - truth.translation()).norm(), 1e-6) << to_string(method);
  }
  // Ignoring the distortion would cost millimetres: the test above really exercises it.
  CameraInfo pinhole = camera;
  pinhole.D = {0, 0, 0, 0, 0};
  const PoseResult wrong = solve_pose(map, pinhole, T_camera_projector, obs, PoseMethod::refined, settings);
  EXPECT_GT((wrong.T_world_camera.translation() - truth.translation()).norm(), 1e-3);
}

TEST_F(PlanarPose, CovarianceMatchesMonteCarloSpread) {
  std::mt19937 rng(99);
  const Eigen::Isometry3d truth = look_at_wall(1.2, 20 * kDeg, 0.0);
  const int trials = 400;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();
  for (int i = 0; i < trials; ++i) {
    const PoseResult r = solve_pose(map, camera, T_camera_projector, observe(map, camera, truth, 0.3, rng),
                                    PoseMethod::refined, settings);
    ASSERT_TRUE(r.has_pose());
    const Eigen::Vector3d e = r.T_world_camera.translation() - truth.translation();
    sum += e;
    sum2 += e.cwiseProduct(e);
    predicted += r.covariance.diagonal().head<3>().cwiseSqrt();
  }
  const Eigen::Vector3d mean = sum / trials;
  const Eigen::Vector3d empirical = (sum2 / trials - mean.cwiseProduct(mean)).cwiseSqrt();
  predicted /= trials;
  for (int a = 0; a < 3; ++a) {
    const double ratio = predicted(a) / empirical(a);
    EXPECT_GT(ratio, 0.75) << "axis " << a << " predicted " << predicted(a) << " empirical " << empirical(a);
    EXPECT_LT(ratio, 1.33) << "axis " << a << " predicted " << predicted(a) << " empirical " << empirical(a);
  }
}

TEST_F(PlanarPose, LostAndDegradedReasons) {
  std::mt19937 rng(5);
  const Eigen::Isometry3d truth = look_at_wall(1.2, 0.0, 0.0);
  auto obs = observe(map, camera, truth, 0.0, rng);

  PoseResult r = solve_pose(map, camera, T_camera_projector, {}, PoseMethod::refined, settings);
  EXPECT_EQ(r.outcome.code, Code::insufficient_data) << r.outcome.to_string();
  EXPECT_FALSE(r.has_pose());

  std::vector<TagObservation> unknown = {obs[0]};
  unknown[0].id = 99;
  r = solve_pose(map, camera, T_camera_projector, unknown, PoseMethod::refined, settings);
  EXPECT_EQ(r.outcome.code, Code::insufficient_data) << r.outcome.to_string();
  EXPECT_EQ(r.tags_ignored, 1);

  std::vector<TagObservation> other_family = {obs[0]};
  other_family[0].family = "tag25h9";
  EXPECT_EQ(solve_pose(map, camera, T_camera_projector, other_family, PoseMethod::refined, settings).outcome.code,
            Code::insufficient_data);

  // One tag: a pose, but degraded.
  r = solve_pose(map, camera, T_camera_projector, {obs[3]}, PoseMethod::homography, settings);
  EXPECT_EQ(r.outcome.code, Code::degraded) << r.outcome.to_string();
  EXPECT_EQ(r.tags_used, 1);
  EXPECT_LT((r.T_world_camera.translation() - truth.translation()).norm(), 1e-6);

  PoseSettings strict = settings;
  strict.min_tags = 3;
  strict.min_tags_ok = 3;
  r = solve_pose(map, camera, T_camera_projector, {obs[0], obs[1]}, PoseMethod::refined, strict);
  EXPECT_EQ(r.outcome.code, Code::insufficient_data) << r.outcome.to_string();
  EXPECT_EQ(r.tags_used, 2);

  // A tag whose corners are 12 px off: with plain least squares (the outlier test off), RMS too
  // high, lost; the robust default drops those corners and keeps the exact pose.
  PoseSettings plain = settings;
  plain.huber_delta_px = 0.0;
  plain.outlier_factor = 0.0;
  auto corrupted = obs;
  for (auto& c : corrupted[5].corners_px) c += Eigen::Vector2d(12.0, -9.0);
  for (auto& c : corrupted[6].corners_px) c += Eigen::Vector2d(-12.0, 9.0);
  r = solve_pose(map, camera, T_camera_projector, corrupted, PoseMethod::refined, plain);
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
  EXPECT_GT(r.rms_px, plain.max_rms_px);
  r = solve_pose(map, camera, T_camera_projector, corrupted, PoseMethod::refined, settings);
  EXPECT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  EXPECT_EQ(r.outlier_rejected_ids, (std::vector<int>{obs[5].id, obs[6].id}));
  EXPECT_EQ(r.corners_rejected, 8);
  EXPECT_EQ(r.corners_used, 4 * (static_cast<int>(obs.size()) - 2));
  EXPECT_LT((r.T_world_camera.translation() - truth.translation()).norm(), 1e-6);

  // Slightly off: degraded without the outlier test; with it, that tag's corners are dropped.
  auto shifted = obs;
  for (auto& c : shifted[5].corners_px) c += Eigen::Vector2d(7.0, 0.0);
  r = solve_pose(map, camera, T_camera_projector, shifted, PoseMethod::refined, plain);
  EXPECT_EQ(r.outcome.code, Code::degraded) << r.outcome.to_string();
  EXPECT_GT(r.rms_px, plain.warn_rms_px);
  EXPECT_LE(r.rms_px, plain.max_rms_px);
  r = solve_pose(map, camera, T_camera_projector, shifted, PoseMethod::refined, settings);
  EXPECT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  EXPECT_EQ(r.outlier_rejected_ids, std::vector<int>{obs[5].id});
  EXPECT_LT((r.T_world_camera.translation() - truth.translation()).norm(), 1e-6);

  // NaN corners: that tag is dropped, the rest still gives an exact pose.
  auto with_nan = obs;
  with_nan[2].corners_px[1].x() = std::nan("");
  r = solve_pose(map, camera, T_camera_projector, with_nan, PoseMethod::homography, settings);
  EXPECT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  EXPECT_EQ(r.tags_used, static_cast<int>(obs.size()) - 1);
  EXPECT_EQ(r.tags_ignored, 1);

  // The same id twice in one frame: both copies are distrusted.
  auto twice = obs;
  twice.push_back(obs[4]);
  r = solve_pose(map, camera, T_camera_projector, twice, PoseMethod::refined, settings);
  EXPECT_EQ(r.tags_used, static_cast<int>(obs.size()) - 1);
  EXPECT_EQ(r.tags_ignored, 2);
}

TEST_F(PlanarPose, EstimatorFlagsPoseJumps) {
  std::mt19937 rng(6);
  PoseEstimator estimator(map, camera, T_camera_projector, settings);
  EXPECT_EQ(estimator.method(), PoseMethod::refined);
  const Eigen::Isometry3d a = look_at_wall(1.2, 0.0, 0.0);
  Eigen::Isometry3d b = a;
  b.translation().x() += 0.10;
  EXPECT_EQ(estimator.estimate(observe(map, camera, a, 0.0, rng), 10.0).outcome.code, Code::ok);
  // Noise-free and all tags seen: only the jump can degrade this pose.
  const PoseResult jumped = estimator.estimate(observe(map, camera, b, 0.0, rng), 10.033);
  EXPECT_EQ(jumped.outcome.code, Code::degraded) << jumped.outcome.to_string();
  // Long after the previous pose, a different pose is normal re-acquisition.
  EXPECT_EQ(estimator.estimate(observe(map, camera, a, 0.0, rng), 12.0).outcome.code, Code::ok);
  // Small motion in a frame period is fine.
  Eigen::Isometry3d c = a;
  c.translation().x() += 0.01;
  EXPECT_EQ(estimator.estimate(observe(map, camera, c, 0.0, rng), 12.033).outcome.code, Code::ok);
}

TEST_F(PlanarPose, TiltedBoardUsesBoardFrame) {
  // The same poster on a side wall x = 2 facing -x: the homography runs in board coordinates.
  std::vector<TagMapEntry> tags;
  Eigen::Isometry3d T_world_wall = Eigen::Isometry3d::Identity();
  T_world_wall.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T_world_wall.translation() = Eigen::Vector3d(2.0, 0.3, 0.5);
  for (const auto& tag : map.tags) {
    TagMapEntry moved = tag;
    for (auto& c : moved.corners_world_m) c = T_world_wall * c;
    tags.push_back(moved);
  }
  const TagMap side = make_tag_map("side", "tag36h11", tags, "side");
  const Eigen::Isometry3d truth = T_world_wall * look_at_wall(1.0, 15 * kDeg, 5 * kDeg);
  std::mt19937 rng(7);
  const auto obs = observe(side, camera, truth, 0.0, rng);
  ASSERT_GE(obs.size(), 6u);
  for (PoseMethod method : {PoseMethod::homography, PoseMethod::refined}) {
    const PoseResult r = solve_pose(side, camera, T_camera_projector, obs, method, settings);
    ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
    EXPECT_LT((r.T_world_camera.translation() - truth.translation()).norm(), 1e-6) << to_string(method);
    EXPECT_LT(rotation_error_rad(r.T_world_camera, truth), 1e-6);
  }
}

TEST(PoseSettings, ValidateCollectsEveryViolation) {
  PoseSettings s;
  s.method = "magic";
  s.min_tags = 0;
  s.max_rms_px = -1;
  s.max_jump_m = std::nan("");
  try {
    s.validate("pose.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const char* key :
         {"pose.yaml", "method = \"magic\"", "min_tags = 0", "max_rms_px = -1.0", "max_jump_m = nan"}) {
      EXPECT_NE(msg.find(key), std::string::npos) << key << " in " << msg;
    }
  }
  CameraInfo bad = testing::test_camera();
  bad.K(0, 0) = 0.0;
  EXPECT_THROW(PoseEstimator(TagMap{}, bad, Eigen::Isometry3d::Identity(), PoseSettings{}), std::invalid_argument);
}

}  // namespace mpar::planar_pose
