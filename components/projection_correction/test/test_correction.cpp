// SPDX-License-Identifier: Apache-2.0
// The estimator on synthetic marks: it recovers the issue's perturbation (focal +1 %, 2 mm, 0.3 deg)
// from a few poses of an experiment-3-like sweep, keeps outliers out, and refuses too few marks,
// a degenerate layout, a correction beyond its bounds and one that would not lower the residual.
#include <gtest/gtest.h>

#include <cmath>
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
using testing::SweepPose;
using testing::true_projector;

std::vector<Observation> sweep(const std::vector<SweepPose>& poses, const ProjectorCalibration& believed,
                               const ProjectorCalibration& truth, double noise_mm, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Observation> out;
  double stamp_s = 0.0;
  for (const SweepPose& p : poses) {
    out.push_back(
        make_observation(stamp_s, camera_pose(p.distance_m, p.angle_deg, truth), believed, truth, noise_mm, rng));
    stamp_s += 1.0;
  }
  return out;
}

void print(const char* name, const CorrectionResult& r, const ProjectorCalibration& truth) {
  const auto e = calibration_error(r.corrected, truth);
  std::printf(
      "%s: %s; focal %.4f %%, T %.3f mm %.4f deg, principal point %.3f px; RMS %.3f -> %.3f mm, median %.3f -> "
      "%.3f mm, %d/%d inliers, %d poses, %d iterations, conditioning %.3g; sigma rot %.4f deg, t %.3f mm, focal %.4f "
      "%%, cx %.3f px\n",
      name, r.outcome.to_string().c_str(), e.focal_percent, e.translation_mm, e.rotation_deg, e.principal_px,
      r.rms_before_mm, r.rms_after_mm, r.median_before_mm, r.median_after_mm, r.inliers, r.marks, r.poses, r.iterations,
      r.normal_conditioning, r.sigma.rotation_rad.norm() * 180.0 / testing::kPi, 1000.0 * r.sigma.translation_m.norm(),
      100.0 * r.sigma.focal_x_scale, r.sigma.cx_px);
}

const std::vector<SweepPose> kFivePoses = {{0.9, -40.0}, {1.0, 20.0}, {1.15, 0.0}, {1.3, -20.0}, {1.4, 40.0}};
const std::vector<SweepPose> kThreePoses = {{0.9, -40.0}, {1.15, 0.0}, {1.4, 40.0}};

TEST(EstimateCorrection, RecoversTheIssuePerturbationFromFivePoses) {
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration believed = issue_perturbation(truth);
  const auto before = calibration_error(believed, truth);
  const CorrectionResult r = estimate_correction(sweep(kFivePoses, believed, truth, 0.2, 1), believed, {});
  print("five poses", r, truth);
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  const auto e = calibration_error(r.corrected, truth);
  EXPECT_NEAR(before.focal_percent, 1.0, 1e-9);
  EXPECT_EQ(r.marks, 150);
  EXPECT_EQ(r.inliers, 150);
  EXPECT_EQ(r.poses, 5);
  // Measured: focal 0.0034 % (1-sigma 0.0089 %), T 0.109 mm (0.153) and 0.0093 deg (0.0076),
  // principal point 0.25 px; RMS 14.7 -> 0.272 mm (the noise floor: 0.2 mm per axis, 0.28 mm in plane).
  EXPECT_LT(e.focal_percent, 0.03);
  EXPECT_LT(e.translation_mm, 0.5);
  EXPECT_LT(e.rotation_deg, 0.03);
  EXPECT_LT(e.principal_px, 0.8);
  EXPECT_GT(r.rms_before_mm, 5.0);
  EXPECT_LT(r.rms_after_mm, 0.5);
  // The sigmas are the spread of the estimate: each error within ~3 sigma.
  EXPECT_GT(r.sigma.focal_x_scale, 0.00003);
  EXPECT_LT(r.sigma.focal_x_scale, 0.0003);
}

TEST(EstimateCorrection, RecoversTheIssuePerturbationFromThreePoses) {
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration believed = issue_perturbation(truth);
  const CorrectionResult r = estimate_correction(sweep(kThreePoses, believed, truth, 0.2, 2), believed, {});
  print("three poses", r, truth);
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  const auto e = calibration_error(r.corrected, truth);
  // Measured: focal 0.0007 % (1-sigma 0.0117 %), T 0.045 mm (0.203) and 0.0102 deg (0.0093); RMS 17.4 -> 0.283 mm.
  EXPECT_LT(e.focal_percent, 0.035);
  EXPECT_LT(e.translation_mm, 0.6);
  EXPECT_LT(e.rotation_deg, 0.03);
  EXPECT_LT(r.rms_after_mm, 0.5);
}

TEST(EstimateCorrection, AWindowDrawnWithTwoCalibrationsGivesOneCorrection) {
  // Frames drawn before and after an earlier correction: each carries its own calibration, the
  // estimate is relative to the reference only.
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration given = issue_perturbation(truth);
  Correction half;
  half.focal_x_scale = half.focal_y_scale = -0.005;
  half.translation_m = Eigen::Vector3d(0.0, 0.001, 0.0);
  const ProjectorCalibration partly = apply_correction(given, half);
  std::mt19937 rng(20);
  std::vector<Observation> obs;
  for (std::size_t i = 0; i < kFivePoses.size(); ++i) {
    const auto& p = kFivePoses[i];
    obs.push_back(make_observation(static_cast<double>(i), camera_pose(p.distance_m, p.angle_deg, truth),
                                   i % 2 == 0 ? given : partly, truth, 0.2, rng));
  }
  const CorrectionResult r = estimate_correction(obs, partly, {});
  print("two calibrations", r, truth);
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  const auto e = calibration_error(r.corrected, truth);
  // Measured: focal 0.0166 % (1-sigma 0.0082 %), T 0.221 mm (0.140) 0.0041 deg; RMS 12.4 -> 0.250 mm.
  EXPECT_LT(e.focal_percent, 0.05);
  EXPECT_LT(e.translation_mm, 0.7);
  EXPECT_LT(e.rotation_deg, 0.03);
  EXPECT_LT(r.rms_after_mm, 0.5);
}

TEST(EstimateCorrection, SeparateFocalLengths) {
  const ProjectorCalibration truth = true_projector();
  Correction c;
  c.focal_x_scale = 0.01;
  c.focal_y_scale = 0.004;
  c.cx_px = 3.0;
  c.cy_px = -2.0;
  const ProjectorCalibration given = apply_correction(truth, c);
  CorrectionSettings s;
  s.focal = FocalMode::separate;
  const CorrectionResult r = estimate_correction(sweep(kFivePoses, given, truth, 0.2, 21), given, s);
  print("separate focal lengths", r, truth);
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  const auto e = calibration_error(r.corrected, truth);
  // Measured: focal 0.0195 % (1-sigma 0.0095 %), principal point 0.15 px, T 0.215 mm; RMS 8.03 -> 0.287 mm.
  EXPECT_LT(e.focal_percent, 0.06);
  EXPECT_LT(e.principal_px, 0.6);
  EXPECT_LT(e.translation_mm, 0.7);
  EXPECT_GT(r.sigma.focal_y_scale, 0.0);
  // With one common scale the 0.6 % aspect error cannot be explained: measured RMS after 1.28 mm.
  const CorrectionResult common = estimate_correction(sweep(kFivePoses, given, truth, 0.2, 21), given, {});
  print("one scale for both", common, truth);
  EXPECT_GT(common.rms_after_mm, 2.0 * r.rms_after_mm);
}

// The nearest of the planes (normal . X + d = 0) the ray of `c` through u meets, and that plane's normal.
std::pair<Eigen::Vector3d, Eigen::Vector3d> corner_point(const ProjectorCalibration& c, const Eigen::Isometry3d& T_wc,
                                                         const Eigen::Vector2d& u, const std::vector<Plane>& planes) {
  const Eigen::Isometry3d T_wp = T_wc * c.T_camera_projector;
  const Eigen::Vector3d o = T_wp.translation();
  const Eigen::Vector3d dir =
      T_wp.linear() * Eigen::Vector3d((u.x() - c.cx_px) / c.fx_px, (u.y() - c.cy_px) / c.fy_px, 1.0);
  double best = 1e9;
  Eigen::Vector3d normal = planes[0].normal;
  for (const Plane& p : planes) {
    const double t = -(p.normal.dot(o) + p.d_m) / p.normal.dot(dir);
    if (t > 0.0 && t < best) {
      best = t;
      normal = p.normal;
    }
  }
  return {o + best * dir, normal};
}

TEST(EstimateCorrection, ACornerWithPerMarkNormals) {
  // Experiment 4's corner: the wall z = 0 and a side wall x = 0.25 m (normal -x); each mark gives
  // the normal of the plane it landed on.
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration given = issue_perturbation(truth);
  const std::vector<Plane> planes = {{Eigen::Vector3d::UnitZ(), 0.0}, {-Eigen::Vector3d::UnitX(), 0.25}};
  std::mt19937 rng(22);
  std::normal_distribution<double> noise(0.0, 0.0002);
  std::vector<Observation> obs;
  int side = 0;
  const std::vector<SweepPose> poses = {{0.9, -30.0}, {1.0, 0.0}, {1.1, 30.0}};
  for (const SweepPose& p : poses) {
    Observation o;
    o.T_world_camera = camera_pose(p.distance_m, p.angle_deg, truth);
    o.calibration = given;
    for (int r = 0; r < 5; ++r) {
      for (int c = 0; c < 6; ++c) {
        const Eigen::Vector2d u(192.0 + 1536.0 * c / 5, 108.0 + 864.0 * r / 4);
        Mark m;
        m.planned_world_m = corner_point(given, o.T_world_camera, u, planes).first;
        const auto [landed, normal] = corner_point(truth, o.T_world_camera, u, planes);
        // Noise in the landed plane.
        const Eigen::Vector3d e1 = normal.cross(Eigen::Vector3d::UnitY()).normalized();
        m.landed_world_m = landed + noise(rng) * e1 + noise(rng) * Eigen::Vector3d::UnitY();
        m.surface_normal_world = normal;
        side += normal.x() != 0.0 ? 1 : 0;
        o.marks.push_back(m);
      }
    }
    obs.push_back(o);
  }
  const CorrectionResult r = estimate_correction(obs, given, {});
  print("corner", r, truth);
  std::printf("corner: %d of 90 marks on the side wall\n", side);
  ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
  EXPECT_GT(side, 10);  // measured 40 of 90
  const auto e = calibration_error(r.corrected, truth);
  // Measured: focal 0.0066 % (1-sigma 0.0234 %), T 0.100 mm (0.193) 0.0148 deg (0.0212); RMS 6.77 -> 0.283 mm.
  EXPECT_LT(e.focal_percent, 0.07);
  EXPECT_LT(e.translation_mm, 0.6);
  EXPECT_LT(e.rotation_deg, 0.05);
  EXPECT_LT(r.rms_after_mm, 0.5);
}

TEST(EstimateCorrection, OutliersAreLeftOut) {
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration believed = issue_perturbation(truth);
  std::vector<Observation> obs = sweep(kFivePoses, believed, truth, 0.2, 3);
  // Every 10th mark 20 mm off in the wall plane, in a direction that turns with the mark.
  int k = 0, outliers = 0;
  for (Observation& o : obs) {
    for (Mark& m : o.marks) {
      if (k++ % 10 == 0) {
        const double a = 0.7 * k;
        m.landed_world_m += 0.020 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
        ++outliers;
      }
    }
  }
  for (Loss loss : {Loss::huber, Loss::cauchy}) {
    CorrectionSettings s;
    s.loss = loss;
    const CorrectionResult r = estimate_correction(obs, believed, s);
    print(loss == Loss::huber ? "outliers, huber" : "outliers, cauchy", r, truth);
    ASSERT_TRUE(r.outcome.ok()) << r.outcome.to_string();
    EXPECT_EQ(r.inliers, r.marks - outliers);
    const auto e = calibration_error(r.corrected, truth);
    // Measured (huber / cauchy): focal 0.0142 / 0.0046 %, T 0.193 / 0.105 mm, 0.0134 / 0.0062 deg,
    // RMS of the inliers 14.2 -> 0.300 / 0.290 mm.
    EXPECT_LT(e.focal_percent, 0.04);
    EXPECT_LT(e.translation_mm, 0.6);
    EXPECT_LT(e.rotation_deg, 0.04);
    EXPECT_LT(r.rms_after_mm, 0.5);
    int flagged = 0;
    for (const MarkResidual& m : r.residuals) flagged += m.inlier ? 0 : 1;
    EXPECT_EQ(flagged, outliers);
  }
}

TEST(EstimateCorrection, TooFewMarksOrPosesAreInsufficientData) {
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration believed = issue_perturbation(truth);
  std::vector<Observation> obs = sweep(kThreePoses, believed, truth, 0.2, 4);
  for (Observation& o : obs) o.marks.resize(5);
  CorrectionResult r = estimate_correction(obs, believed, {});
  EXPECT_EQ(r.outcome.code, Code::insufficient_data) << r.outcome.to_string();
  EXPECT_EQ(r.marks, 15);

  obs = sweep({{1.0, 0.0}, {1.02, 1.0}}, believed, truth, 0.2, 4);  // two frames of one pose
  r = estimate_correction(obs, believed, {});
  EXPECT_EQ(r.outcome.code, Code::insufficient_data) << r.outcome.to_string();
  EXPECT_EQ(r.poses, 1);

  r = estimate_correction({}, believed, {});
  EXPECT_EQ(r.outcome.code, Code::insufficient_data);
}

TEST(EstimateCorrection, OneFrontoParallelPoseWithFocalAndDistanceFreeIsDegenerate) {
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration believed = issue_perturbation(truth);
  CorrectionSettings s;
  s.min_poses = 1;
  std::vector<Observation> obs = sweep({{1.1, 0.0}}, believed, truth, 0.2, 5);
  const CorrectionResult all = estimate_correction(obs, believed, s);
  print("fronto-parallel, all free", all, truth);
  // Measured: conditioning 1.2e-16 at the start (a focal scale is a move along the axis at one distance).
  EXPECT_EQ(all.outcome.code, Code::degenerate) << all.outcome.to_string();
  EXPECT_LT(all.normal_conditioning, 1e-9);
  s.estimate_rotation = false;
  s.estimate_principal_point = false;
  const CorrectionResult fz = estimate_correction(obs, believed, s);
  print("fronto-parallel, focal + translation", fz, truth);
  // Measured: conditioning 5.1e-7 at the start (the rig's 2 deg tilt barely separates them).
  EXPECT_EQ(fz.outcome.code, Code::degenerate) << fz.outcome.to_string();
  EXPECT_LT(fz.normal_conditioning, s.min_conditioning);
  EXPECT_EQ(fz.iterations, 0);
  // Held focal length: the same single pose constrains the translation alone.
  s.focal = FocalMode::fixed;
  const CorrectionResult t = estimate_correction(obs, believed, s);
  print("fronto-parallel, translation only", t, truth);
  // Measured: conditioning 0.386; the translation cannot explain the 1 % focal error (13.4 mm > 10 mm bound).
  EXPECT_NE(t.outcome.code, Code::degenerate) << t.outcome.to_string();
  EXPECT_GT(t.normal_conditioning, 0.1);
}

TEST(EstimateCorrection, ACorrectionBeyondItsBoundIsRefused) {
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration believed = issue_perturbation(truth);
  const std::vector<Observation> obs = sweep(kFivePoses, believed, truth, 0.2, 6);
  CorrectionSettings s;
  s.max_focal_percent = 0.5;  // the perturbation is 1 %
  CorrectionResult r = estimate_correction(obs, believed, s);
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
  s = CorrectionSettings{};
  s.max_translation_mm = 1.0;  // 2 mm
  r = estimate_correction(obs, believed, s);
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
  s = CorrectionSettings{};
  s.max_rotation_deg = 0.1;  // 0.3 deg
  r = estimate_correction(obs, believed, s);
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
}

TEST(EstimateCorrection, ACorrectCalibrationIsLeftAlone) {
  // Nothing to correct: the fit only chases the noise, which is not enough improvement.
  const ProjectorCalibration truth = true_projector();
  const CorrectionResult r = estimate_correction(sweep(kFivePoses, truth, truth, 0.2, 7), truth, {});
  print("true calibration", r, truth);
  // Measured: RMS 0.301 mm before, 0.298 mm after: 1 % better, 10 % needed.
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
  EXPECT_LT(r.rms_before_mm, 0.5);
  EXPECT_LT(r.rms_before_mm - r.rms_after_mm, 0.03);
}

TEST(EstimateCorrection, NonFiniteInputIsInvalid) {
  const ProjectorCalibration truth = true_projector();
  std::vector<Observation> obs = sweep(kThreePoses, truth, truth, 0.2, 8);
  obs[1].marks[3].landed_world_m.x() = std::nan("");
  EXPECT_EQ(estimate_correction(obs, truth, {}).outcome.code, Code::invalid_input);
  obs = sweep(kThreePoses, truth, truth, 0.2, 8);
  obs[0].surface_world.normal.setZero();
  EXPECT_EQ(estimate_correction(obs, truth, {}).outcome.code, Code::invalid_input);
}

TEST(EstimateCorrection, MarksBehindTheProjectorAreNotUsable) {
  const ProjectorCalibration truth = true_projector();
  std::vector<Observation> obs = sweep(kThreePoses, truth, truth, 0.2, 9);
  const int total = static_cast<int>(obs.size() * obs[0].marks.size());
  // A planned point behind the projector cannot have been drawn.
  obs[0].marks[0].planned_world_m = obs[0].T_world_camera.translation() + Eigen::Vector3d(0.0, 0.0, 1.0);
  const CorrectionResult r = estimate_correction(obs, truth, {});
  EXPECT_EQ(r.marks, total - 1);
}

TEST(EstimateCorrection, PerMarkSurfaceNormalsGiveTheSameEstimate) {
  // A non-planar surface is given per mark; on the wall this is the same plane.
  const ProjectorCalibration truth = true_projector();
  const ProjectorCalibration believed = issue_perturbation(truth);
  std::vector<Observation> obs = sweep(kFivePoses, believed, truth, 0.2, 10);
  const CorrectionResult a = estimate_correction(obs, believed, {});
  for (Observation& o : obs) {
    o.surface_world.normal = Eigen::Vector3d::UnitX();  // ignored: each mark gives its own
    for (Mark& m : o.marks) m.surface_normal_world = Eigen::Vector3d::UnitZ();
  }
  const CorrectionResult b = estimate_correction(obs, believed, {});
  ASSERT_TRUE(a.outcome.ok());
  ASSERT_TRUE(b.outcome.ok());
  // The plane through each noisy landed point differs from z = 0 only by the noise's z (0 here).
  EXPECT_NEAR(a.corrected.fx_px, b.corrected.fx_px, 1e-6);
  EXPECT_NEAR(a.rms_after_mm, b.rms_after_mm, 1e-6);
}

}  // namespace
}  // namespace mpar::projection_correction
