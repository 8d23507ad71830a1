// SPDX-License-Identifier: Apache-2.0
// The Corrector over a stream of frames: it applies a correction once its window holds enough
// poses, keeps it when the later marks confirm it, and rolls back one that later marks refute.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "correction_scene.hpp"
#include "mpar/projection_correction/correction.hpp"

namespace mpar::projection_correction {
namespace {

using testing::calibration_error;
using testing::camera_pose;
using testing::issue_perturbation;
using testing::make_observation;
using testing::true_projector;

// The sweep's poses, 10 frames at each (a frame every 0.1 s).
struct Frame {
  double stamp_s;
  Eigen::Isometry3d T_world_camera;
};
std::vector<Frame> sweep_frames(const ProjectorCalibration& truth, int repeats = 1) {
  const double distances[] = {0.9, 1.1, 1.3, 1.0, 1.2, 1.4};
  const double angles[] = {-40.0, 20.0, 0.0, -20.0, 40.0, 10.0};
  std::vector<Frame> out;
  double t = 0.0;
  for (int k = 0; k < repeats; ++k) {
    for (int p = 0; p < 6; ++p) {
      for (int f = 0; f < 10; ++f, t += 0.1) out.push_back({t, camera_pose(distances[p], angles[p], truth)});
    }
  }
  return out;
}

TEST(Corrector, ConvergesOnTheIssuePerturbationAndKeepsIt) {
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration given = issue_perturbation(truth);
  CorrectorSettings s;
  Corrector corrector(given, s);
  std::mt19937 rng(11);
  double first_applied_s = -1.0;
  for (const Frame& f : sweep_frames(truth, 2)) {
    const bool changed =
        corrector.add(make_observation(f.stamp_s, f.T_world_camera, corrector.current(), truth, 0.2, rng, 4, 3));
    if (changed && first_applied_s < 0.0) first_applied_s = f.stamp_s;
  }
  const auto e = calibration_error(corrector.current(), truth);
  std::printf(
      "corrector: first applied at %.1f s, %d applied, %d rollbacks, state %s (%s); focal %.4f %%, T %.3f mm %.4f "
      "deg; verify RMS %.3f mm with, %.3f mm without\n",
      first_applied_s, corrector.corrections_applied(), corrector.rollbacks(), state_name(corrector.state()),
      corrector.last_outcome().to_string().c_str(), e.focal_percent, e.translation_mm, e.rotation_deg,
      corrector.verify_rms_corrected_mm(), corrector.verify_rms_replaced_mm());
  EXPECT_EQ(corrector.rollbacks(), 0);
  EXPECT_GE(corrector.corrections_applied(), 1);
  EXPECT_EQ(corrector.state(), CorrectorState::accepted);
  // Measured: applied at 2.0 s (the first frame of the third pose), kept on the later marks (RMS
  // 0.287 mm with it, 9.67 mm with the given calibration); focal 0.0087 %, T 0.129 mm 0.0016 deg.
  EXPECT_GT(first_applied_s, 0.0);
  EXPECT_LT(first_applied_s, 3.0);
  EXPECT_LT(e.focal_percent, 0.03);
  EXPECT_LT(e.translation_mm, 0.5);
  EXPECT_LT(e.rotation_deg, 0.03);
  EXPECT_LT(corrector.verify_rms_corrected_mm(), 0.9);
  EXPECT_GT(corrector.verify_rms_replaced_mm(), 5.0);
  EXPECT_LE(corrector.window_size(), static_cast<std::size_t>(s.max_observations));
  // The marks drawn with the corrected calibration land where planned.
  std::vector<Observation> check;
  for (const Frame& f : sweep_frames(truth)) {
    check.push_back(make_observation(f.stamp_s, f.T_world_camera, corrector.current(), truth, 0.0, rng, 4, 3));
  }
  double worst_mm = 0.0;
  for (const Observation& o : check) {
    for (const Mark& m : o.marks) worst_mm = std::max(worst_mm, 1000.0 * (m.landed_world_m - m.planned_world_m).norm());
  }
  std::printf("corrector: worst mark error with the correction %.3f mm\n", worst_mm);
  // Measured: 0.193 mm over the sweep (issue 14: median <= 1.0 mm).
  EXPECT_LT(worst_mm, 0.6);
}

TEST(Corrector, RollsBackACorrectionLaterMarksRefute) {
  // The calibration is right, but until the first correction the tracking reports the camera
  // 0.4 deg and 4 mm off (a tag map error, e.g. on the first tags seen): the marks land off,
  // consistently, and the estimator explains them with a projector correction. From then on the
  // tracking is right (other tags), and the marks drawn with that correction are explained worse by
  // it than by the calibration it replaced: rolled back.
  const ProjectorCalibration truth = true_projector();
  CorrectorSettings s;
  Corrector corrector(truth, s);
  Eigen::Isometry3d bias = Eigen::Isometry3d::Identity();
  bias.linear() = Eigen::AngleAxisd(testing::deg(0.4), Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  bias.translation() = Eigen::Vector3d(0.004, 0.0, 0.0);
  std::mt19937 rng(12);
  bool applied_during_bias = false;
  for (const Frame& f : sweep_frames(truth)) {
    const Eigen::Isometry3d reported = f.T_world_camera * bias;
    const bool biased = corrector.corrections_applied() == 0;
    corrector.add(make_observation(f.stamp_s, f.T_world_camera, corrector.current(), truth, 0.2, rng, 4, 3,
                                   biased ? &reported : nullptr));
    if (biased && corrector.corrections_applied() > 0) applied_during_bias = true;
    if (corrector.rollbacks() > 0) break;
  }
  std::printf("rollback: %d applied, %d rollbacks, state %s (%s)\n", corrector.corrections_applied(),
              corrector.rollbacks(), state_name(corrector.state()), corrector.last_outcome().to_string().c_str());
  EXPECT_TRUE(applied_during_bias);
  EXPECT_EQ(corrector.rollbacks(), 1);
  EXPECT_EQ(corrector.state(), CorrectorState::rolled_back);
  EXPECT_EQ(corrector.last_outcome().code, Code::quality_gate);
  // Measured: 14.5 mm with the correction, 0.283 mm with the calibration it replaced (24 marks).
  EXPECT_GT(corrector.verify_rms_corrected_mm(), 5.0);
  EXPECT_LT(corrector.verify_rms_replaced_mm(), 0.9);
  const auto e = calibration_error(corrector.current(), truth);
  EXPECT_EQ(e.focal_percent, 0.0);
  EXPECT_EQ(e.translation_mm, 0.0);
}

TEST(Corrector, WaitsForEnoughPoses) {
  const ProjectorCalibration truth = true_projector();
  Corrector corrector(issue_perturbation(truth), {});
  std::mt19937 rng(13);
  for (int f = 0; f < 20; ++f) {
    EXPECT_FALSE(corrector.add(
        make_observation(0.1 * f, camera_pose(1.0, 0.0, truth), corrector.current(), truth, 0.2, rng, 4, 3)));
  }
  EXPECT_EQ(corrector.state(), CorrectorState::collecting);
  EXPECT_EQ(corrector.last_outcome().code, Code::insufficient_data);
  EXPECT_EQ(corrector.corrections_applied(), 0);
}

TEST(Corrector, TheWindowDropsOldObservations) {
  const ProjectorCalibration truth = true_projector();
  CorrectorSettings s;
  s.max_observations = 8;
  s.max_age_s = 0.5;
  Corrector corrector(truth, s);
  std::mt19937 rng(14);
  for (int f = 0; f < 20; ++f) {
    corrector.add(make_observation(0.1 * f, camera_pose(1.0, 0.0, truth), truth, truth, 0.2, rng, 2, 2));
  }
  EXPECT_EQ(corrector.window_size(), 6u);  // 1.4 .. 1.9 s: the age limit binds before the count
}

}  // namespace
}  // namespace mpar::projection_correction
