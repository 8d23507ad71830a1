// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <mpar/icp_tracker/frames.hpp>
#include <mpar/icp_tracker/icp_tracker.hpp>
#include <random>

#include "test_support.hpp"

namespace mpar::icp {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A smooth 1 s camera motion around the corner view: up to ~12 cm and ~6° (≈ 0.35 m/s).
std::vector<Eigen::Isometry3d> moving_views(int n) {
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(n);
    Eigen::Isometry3d T = test::corner_view(0.12 * std::sin(2 * kPi * s), -0.08 * s, 0.05 * std::sin(4 * kPi * s));
    T.linear() =
        T.linear() * Eigen::AngleAxisd(0.1 * std::sin(2 * kPi * s), Eigen::Vector3d::UnitY()).toRotationMatrix();
    out.push_back(T);
  }
  return out;
}

class CornerTracking : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new sim_rig::SceneDescription(sim_rig::load_scene(test::params_file("scene_corner.yaml")));
    model_ = new test::ModelCloud(test::sample_scene(*scene_, 0.006));
    frames_ = new std::vector<test::Frame>(test::render_frames(*scene_, moving_views(30), true));
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete model_;
    delete frames_;
  }

  IcpTracker make_tracker(const IcpSettings& s = {}) const {
    IcpTracker t(s);
    t.set_target(model_->points, model_->normals);
    return t;
  }
  /// A tag pose as the tag estimator would give it: a few mm / tenths of a degree off.
  static Eigen::Isometry3d tag_pose(const test::Frame& f, unsigned seed) {
    return test::perturbed(f.T_world_depth, 0.01, 1.0, seed);
  }
  /// Points with no relation to the model: uniform clutter 1-3 m in front of the camera.
  static std::vector<Eigen::Vector3f> clutter(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> xy(-1.0F, 1.0F), z(1.0F, 3.0F);
    std::vector<Eigen::Vector3f> pts(50000);
    for (auto& p : pts) p = {xy(rng), xy(rng), z(rng)};
    return pts;
  }

  static sim_rig::SceneDescription* scene_;
  static test::ModelCloud* model_;
  static std::vector<test::Frame>* frames_;
};
sim_rig::SceneDescription* CornerTracking::scene_ = nullptr;
test::ModelCloud* CornerTracking::model_ = nullptr;
std::vector<test::Frame>* CornerTracking::frames_ = nullptr;

TEST_F(CornerTracking, WaitsForATagPoseBeforeTracking) {
  IcpTracker t = make_tracker();
  const auto& f = frames_->front();
  const TrackResult r = t.update(f.stamp_s, f.points_depth, std::nullopt);
  EXPECT_EQ(r.outcome.code, Code::not_initialised) << r.outcome.to_string();
  EXPECT_EQ(r.state, TrackState::uninitialised);
  EXPECT_EQ(r.action, TrackAction::none);
  Eigen::Isometry3d nan_tag = f.T_world_depth;
  nan_tag(0, 0) = std::nan("");
  const TrackResult n = t.update(f.stamp_s, f.points_depth, nan_tag);
  EXPECT_EQ(n.state, TrackState::uninitialised);
  EXPECT_EQ(n.action, TrackAction::none);
  EXPECT_EQ(n.outcome.code, Code::invalid_input) << n.outcome.to_string();
  EXPECT_EQ(t.update(std::nan(""), f.points_depth, f.T_world_depth).outcome.code, Code::invalid_input);
}

TEST_F(CornerTracking, InitialisesFromTagThenTracksWithWarmStarts) {
  IcpTracker t = make_tracker();
  double max_t = 0.0, max_r = 0.0;
  for (std::size_t i = 0; i < frames_->size(); ++i) {
    const auto& f = (*frames_)[i];
    // The tag pose is only given on the first frame: the rest must be warm-started.
    const auto tag = i == 0 ? std::optional<Eigen::Isometry3d>(tag_pose(f, 1)) : std::nullopt;
    const TrackResult r = t.update(f.stamp_s, f.points_depth, tag);
    ASSERT_TRUE(r.outcome.ok()) << "frame " << i << ": " << r.outcome.to_string();
    EXPECT_EQ(r.state, TrackState::tracking);
    EXPECT_EQ(r.action, i == 0 ? TrackAction::initialised : TrackAction::tracked);
    const double et = translation_distance_m(r.T_world_depth, f.T_world_depth);
    const double er = rotation_angle_deg(r.T_world_depth, f.T_world_depth);
    max_t = std::max(max_t, et);
    max_r = std::max(max_r, er);
    if (i < 3 || i % 10 == 0)
      std::printf("frame %zu: %s error %.3f mm %.4f deg, %d it, guess off %.1f mm, %.1f ms\n", i,
                  i == 0 ? "init" : "track", et * 1e3, er, r.icp.iterations,
                  translation_distance_m(r.T_world_depth_guess, f.T_world_depth) * 1e3, r.time_ms);
  }
  std::printf("trajectory max error %.3f mm %.4f deg\n", max_t * 1e3, max_r);
  EXPECT_LT(max_t, 1.5e-3);
  EXPECT_LT(max_r, 0.1);
}

TEST_F(CornerTracking, ConstantVelocityPredictionStartsCloserThanThePreviousPose) {
  IcpSettings with;
  IcpSettings without;
  without.constant_velocity_prediction = false;
  IcpTracker a = make_tracker(with);
  IcpTracker b = make_tracker(without);
  double sum_a = 0.0, sum_b = 0.0;
  for (std::size_t i = 0; i < 12; ++i) {
    const auto& f = (*frames_)[i];
    const auto tag = i == 0 ? std::optional<Eigen::Isometry3d>(tag_pose(f, 2)) : std::nullopt;
    const TrackResult ra = a.update(f.stamp_s, f.points_depth, tag);
    const TrackResult rb = b.update(f.stamp_s, f.points_depth, tag);
    ASSERT_TRUE(ra.outcome.ok() && rb.outcome.ok()) << ra.outcome.to_string() << rb.outcome.to_string();
    if (i >= 2) {
      sum_a += translation_distance_m(ra.T_world_depth_guess, f.T_world_depth);
      sum_b += translation_distance_m(rb.T_world_depth_guess, f.T_world_depth);
    }
  }
  std::printf("mean guess error: constant velocity %.2f mm, previous pose %.2f mm\n", sum_a / 10 * 1e3,
              sum_b / 10 * 1e3);
  EXPECT_LT(sum_a, 0.5 * sum_b);
}

TEST_F(CornerTracking, CloudOfAnotherPlaceLosesTrackingAndTheTagReinitialises) {
  IcpTracker t = make_tracker();
  const auto& f0 = (*frames_)[0];
  const auto& f1 = (*frames_)[1];
  const auto& f2 = (*frames_)[2];
  ASSERT_TRUE(t.update(f0.stamp_s, f0.points_depth, tag_pose(f0, 3)).outcome.ok());
  const TrackResult lost = t.update(f1.stamp_s, clutter(5), std::nullopt);
  EXPECT_EQ(lost.action, TrackAction::tracked);
  EXPECT_EQ(lost.state, TrackState::lost);
  // Few clutter points lie near the model: the inlier-ratio gate.
  EXPECT_EQ(lost.outcome.code, Code::quality_gate) << lost.outcome.to_string();
  EXPECT_LT(lost.icp.inlier_ratio, IcpSettings{}.tracking.min_inlier_ratio);
  std::printf("clutter: %s\n", lost.outcome.to_string().c_str());
  // Lost without a tag: stays lost, does not register.
  const TrackResult wait = t.update(f2.stamp_s, f2.points_depth, std::nullopt);
  EXPECT_EQ(wait.state, TrackState::lost);
  EXPECT_EQ(wait.action, TrackAction::none);
  EXPECT_EQ(wait.outcome.code, Code::not_initialised) << wait.outcome.to_string();
  EXPECT_FALSE(t.last_pose().has_value());
  // A tag pose re-initialises.
  const TrackResult re = t.update(f2.stamp_s, f2.points_depth, tag_pose(f2, 4));
  ASSERT_TRUE(re.outcome.ok()) << re.outcome.to_string();
  EXPECT_EQ(re.action, TrackAction::initialised);
  EXPECT_EQ(re.state, TrackState::tracking);
  EXPECT_LT(translation_distance_m(re.T_world_depth, f2.T_world_depth), 1.5e-3);
}

TEST_F(CornerTracking, PointingAwayGivesTooFewPointsAndIsLost) {
  IcpTracker t = make_tracker();
  const auto& f0 = (*frames_)[0];
  ASSERT_TRUE(t.update(f0.stamp_s, f0.points_depth, tag_pose(f0, 6)).outcome.ok());
  // The depth camera turned away from the corner sees nothing (all pixels NaN).
  const auto away = test::render_frames(*scene_, {render::look_at({1.0, 1.0, 0.8}, {3.0, 3.0, 0.8}, {0, 0, 1})}, true);
  const TrackResult r = t.update(f0.stamp_s + 0.033, away[0].points_depth, std::nullopt);
  EXPECT_EQ(r.state, TrackState::lost);
  EXPECT_EQ(r.outcome.code, Code::insufficient_data) << r.outcome.to_string();
  const TrackResult e = t.update(f0.stamp_s + 0.066, {}, std::nullopt);
  EXPECT_EQ(e.state, TrackState::lost);
  EXPECT_EQ(e.outcome.code, Code::not_initialised) << e.outcome.to_string();
}

TEST_F(CornerTracking, ShiftedCloudIsDetectedAsDivergenceOrBadFit) {
  // The view jumps 30 cm between frames (e.g. a dropped stream): the warm start cannot explain
  // it within the step bounds; whatever ICP finds must not be accepted as tracking.
  IcpTracker t = make_tracker();
  const auto& f0 = (*frames_)[0];
  ASSERT_TRUE(t.update(f0.stamp_s, f0.points_depth, tag_pose(f0, 7)).outcome.ok());
  const auto jumped = test::render_frames(*scene_, {test::corner_view(0.3, -0.25, 0.1)}, true);
  const TrackResult r = t.update(f0.stamp_s + 0.033, jumped[0].points_depth, std::nullopt);
  const bool correct = r.outcome.ok() && translation_distance_m(r.T_world_depth, jumped[0].T_world_depth) < 2e-3;
  EXPECT_TRUE(!r.outcome.ok() || correct);
  if (!r.outcome.ok()) {
    EXPECT_EQ(r.state, TrackState::lost);
    EXPECT_TRUE(r.outcome.code == Code::diverged || r.outcome.code == Code::quality_gate) << r.outcome.to_string();
    std::printf("jump: %s\n", r.outcome.to_string().c_str());
  }
}

TEST_F(CornerTracking, SameFrameReinitialisationWhenConfigured) {
  IcpSettings s;
  s.reinitialise_in_same_frame = true;
  IcpTracker t = make_tracker(s);
  const auto& f0 = (*frames_)[0];
  ASSERT_TRUE(t.update(f0.stamp_s, f0.points_depth, tag_pose(f0, 8)).outcome.ok());
  // A 40 cm jump fails tracking (step bound); the same frame's tag pose re-initialises at once.
  const auto jumped = test::render_frames(*scene_, {test::corner_view(0.3, -0.25, 0.1)}, true);
  const TrackResult r = t.update(f0.stamp_s + 0.033, jumped[0].points_depth, tag_pose(jumped[0], 9));
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  EXPECT_EQ(r.action, TrackAction::initialised);
  EXPECT_EQ(r.state, TrackState::tracking);
  EXPECT_LT(translation_distance_m(r.T_world_depth, jumped[0].T_world_depth), 1.5e-3);
  // Clutter with a tag pose: tracking fails, the re-initialisation runs in the same frame (its
  // action) and fails too, with the inlier-ratio gate.
  const TrackResult both = t.update(f0.stamp_s + 0.066, clutter(9), tag_pose(jumped[0], 10));
  EXPECT_EQ(both.state, TrackState::lost);
  EXPECT_EQ(both.action, TrackAction::initialised);
  EXPECT_EQ(both.outcome.code, Code::quality_gate) << both.outcome.to_string();
}

TEST_F(CornerTracking, LiveSettingsTakeEffectOnTheNextUpdate) {
  IcpSettings s;
  IcpTracker t = make_tracker(s);
  const auto& f = *frames_;
  ASSERT_TRUE(t.update(f[0].stamp_s, f[0].points_depth, tag_pose(f[0], 11)).outcome.ok());
  const TrackResult before = t.update(f[1].stamp_s, f[1].points_depth, std::nullopt);
  ASSERT_TRUE(before.outcome.ok()) << before.outcome.to_string();
  EXPECT_EQ(before.icp.source_points_used, 6000);
  // More refinement points: the next registration uses them.
  s.tracking.stages[1].source_points = 3000;
  t.update_live_settings(s);
  const TrackResult fewer = t.update(f[2].stamp_s, f[2].points_depth, std::nullopt);
  ASSERT_TRUE(fewer.outcome.ok()) << fewer.outcome.to_string();
  EXPECT_EQ(fewer.icp.source_points_used, 3000);
  // An RMSE bound below the depth noise (measured rmse 5.1 mm: Kinect-like noise at ~2 m): rejected.
  s.tracking.max_rmse_m = 1e-4;
  t.update_live_settings(s);
  const TrackResult gated = t.update(f[3].stamp_s, f[3].points_depth, std::nullopt);
  EXPECT_EQ(gated.outcome.code, Code::quality_gate) << gated.outcome.to_string();
  EXPECT_GT(gated.icp.rmse_m, 1e-4);
  EXPECT_EQ(gated.state, TrackState::lost);
  std::printf("live gate: rmse %.2f mm rejected by max_rmse_m 0.1 mm\n", gated.icp.rmse_m * 1e3);
  // The default bound again: the next tag pose re-initialises and tracking goes on.
  s.tracking.max_rmse_m = IcpSettings{}.tracking.max_rmse_m;
  t.update_live_settings(s);
  ASSERT_TRUE(t.update(f[4].stamp_s, f[4].points_depth, tag_pose(f[4], 12)).outcome.ok());
  const TrackResult again = t.update(f[5].stamp_s, f[5].points_depth, std::nullopt);
  EXPECT_TRUE(again.outcome.ok()) << again.outcome.to_string();
  EXPECT_EQ(again.action, TrackAction::tracked);
}

TEST(Frames, ProjectorPoseFollowsThePaperComposition) {
  // T_w^p = T_c^p T_d^c T_w^d in the paper's notation == T_world_depth T_depth_camera T_camera_projector.
  Eigen::Isometry3d T_world_camera = render::look_at({1.0, 2.0, 1.5}, {0, 0, 0}, {0, 0, 1});
  Eigen::Isometry3d T_camera_depth = Eigen::Isometry3d::Identity();
  T_camera_depth.translate(Eigen::Vector3d(-0.032, -0.002, 0.004))
      .rotate(Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()));
  Eigen::Isometry3d T_camera_projector = Eigen::Isometry3d::Identity();
  T_camera_projector.translate(Eigen::Vector3d(0.015, 0.1, 0.01));
  const Eigen::Isometry3d T_world_depth = T_world_depth_from_camera(T_world_camera, T_camera_depth);
  const Eigen::Vector3d p_projector(0.1, -0.2, 1.3);
  const Eigen::Vector3d via_camera = T_world_camera * (T_camera_projector * p_projector);
  const Eigen::Vector3d via_depth =
      T_world_projector_from_depth(T_world_depth, T_camera_depth, T_camera_projector) * p_projector;
  EXPECT_LT((via_camera - via_depth).norm(), 1e-12);
  EXPECT_TRUE(T_world_camera_from_depth(T_world_depth, T_camera_depth).isApprox(T_world_camera, 1e-12));
}

}  // namespace
}  // namespace mpar::icp
