// SPDX-License-Identifier: Apache-2.0
// The calibration session driven by the simulated rig's core in lock-step (no middleware): the
// rig moves through the pose set of params/sim_rig_calibrate.yaml (projector gamma, ambient light,
// blur, camera noise sigma 2 grey levels); every camera frame goes to the session and the image it
// answers with lights the next frame, as the sim node does in lock-step. The estimated
// calibration is compared with the sim's truth (issue 13's numbers), and the files it writes are
// read back by the pipeline's loaders.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <opencv2/imgproc.hpp>

#include <mpar/calibration/calibration_files.hpp>
#include <mpar/calibration/calibration_report.hpp>
#include <mpar/calibration/calibration_session.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/runtime/node.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

namespace {

using namespace mpar;
namespace rt = mpar::rt;

const std::string kParams = MPAR_PARAMS_DIR;
const std::string kShare = kParams + "/..";  // params/... names resolve from here

// The calibration node's settings from params/sim_calibrate.yaml, read the way the node reads
// them (a node named "calibration" with that parameter file, SettingsParameters over the run's
// table): one source for this test and the bringup. Relative files resolve against the source
// tree's share layout (kShare).
calibration::CalibrationRunSettings sim_settings(const std::string& dir) {
  rt::NodeOptions o;
  o.name = "calibration";
  o.namespace_ = "/sim_calibration_test";
  o.parameter_files = {kParams + "/sim_calibrate.yaml"};
  rt::Node node(o);
  node_common::SettingsParameters<calibration::CalibrationRunSettings> parameters(
      node, calibration::calibration_run_parameters());
  calibration::CalibrationRunSettings s = parameters.current();
  s.calibration_dir = dir;
  s.max_duration_s = 0.0;  // each test sets the length of its own pose set
  return s;
}

struct SessionRun {
  calibration::SessionResult result;
  int frames = 0;
  double sim_s = 0.0;
  double wall_s = 0.0;
  std::vector<std::string> log;
};

// The projector's pose looking from eye_m at target_m (optical frame: x right, y down, z forward).
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye_m, const Eigen::Vector3d& target_m) {
  const Eigen::Vector3d z = (target_m - eye_m).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye_m;
  return T;
}

// The calibration rig with another pose set.
std::unique_ptr<sim_rig::SimRig> rig_with_poses(const std::vector<Eigen::Isometry3d>& poses, double dwell_s) {
  auto rig = sim_rig::load_rig(kParams + "/sim_rig_calibrate.yaml");
  rig.trajectory.fixed.T_world_anchor = poses;
  rig.trajectory.fixed.dwell_s = dwell_s;
  return std::make_unique<sim_rig::SimRig>(sim_rig::load_scene(kParams + "/scene_planar_wall.yaml"), rig);
}

SessionRun run_session(calibration::CalibrationSession& session, sim_rig::SimRig& rig, double max_sim_s,
                       bool projector_on = true) {
  SessionRun run;
  const auto start = std::chrono::steady_clock::now();
  const double dt = 1.0 / 30.0;
  double t = 0.0;
  sim_rig::SimFrame frame = rig.step(t);
  planar_pose::CameraInfo guess;
  guess.width_px = rig.rig().given.rgb_camera.width;
  guess.height_px = rig.rig().given.rgb_camera.height;
  guess.K = rig.rig().given.rgb_camera.K();
  session.set_camera_guess(guess);
  while (t < max_sim_s) {
    const auto step = session.on_frame(static_cast<std::int64_t>(std::llround(t * 1e9)), frame.image_bgr, "bgr8");
    ++run.frames;
    for (const auto& m : step.messages) {
      run.log.push_back(m.text);
      std::printf("[%.2f s] %s\n", t, m.text.c_str());
    }
    if (step.finished) break;
    if (step.show_image >= 0 && projector_on) {
      cv::Mat bgr;
      cv::cvtColor(session.projector_images()[static_cast<std::size_t>(step.show_image)], bgr, cv::COLOR_GRAY2BGR);
      rig.set_projector_image(bgr);
    }
    t += dt;
    frame = rig.step(t);
  }
  run.sim_s = t;
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.result = session.result();
  return run;
}

TEST(SimCalibration, RecoversTheTrueCalibrationOfTheSimulatedRig) {
  const std::string dir = ::testing::TempDir() + "mpar_sim_calibration_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // A stale calibration is there (the shipped one, the sim's given calibration): the run replaces
  // it and keeps it as the backup.
  std::filesystem::copy_file(kParams + "/calibration/camera.yaml", dir + "/camera.yaml");
  std::filesystem::copy_file(kParams + "/calibration/projector.yaml", dir + "/projector.yaml");
  std::filesystem::copy_file(kParams + "/calibration/camera_projector_extrinsics.yaml",
                             dir + "/camera_projector_extrinsics.yaml");
  // MPAR_SIM_CALIBRATION_RIG: another rig file, for experiments with the sim's settings.
  const char* rig_file = std::getenv("MPAR_SIM_CALIBRATION_RIG");
  auto rig = sim_rig::SimRig::from_files(kParams + "/scene_planar_wall.yaml",
                                         rig_file ? rig_file : kParams + "/sim_rig_calibrate.yaml");
  // The run ends with the pose set (the sim then holds the last pose).
  auto settings = sim_settings(dir);
  const auto& poses = rig->rig().trajectory.fixed;
  settings.max_duration_s = static_cast<double>(poses.T_world_anchor.size()) * poses.dwell_s;
  calibration::CalibrationSession session(settings, kShare);
  const SessionRun run = run_session(session, *rig, settings.max_duration_s + 5.0);
  std::printf("%d frames, %.1f s sim time, %.1f s wall time, %d views\n", run.frames, run.sim_s, run.wall_s,
              run.result.views);
  ASSERT_TRUE(run.result.outcome.ok()) << run.result.outcome.to_string();
  ASSERT_TRUE(run.result.calibration.has_value());
  const auto& cal = *run.result.calibration;
  const auto& truth = rig->rig().truth;
  calibration::DeviceIntrinsics camera_truth, projector_truth;
  camera_truth.K = truth.rgb_camera.K();
  projector_truth.K = truth.projector.K();
  const auto cam_err = calibration::device_errors(cal.camera, camera_truth);
  const auto proj_err = calibration::device_errors(cal.projector, projector_truth);
  const auto T_err = calibration::transform_errors(cal.T_camera_projector, truth.T_camera_projector);
  std::printf("camera RMS %.3f px, projector RMS %.3f px\n", cal.camera_rms_px, cal.projector_rms_px);
  std::printf("camera f %+.4f %% %+.4f %%, c %+.3f %+.3f px\n", cam_err.fx_percent, cam_err.fy_percent, cam_err.cx_px,
              cam_err.cy_px);
  std::printf("projector f %+.4f %% %+.4f %%, c %+.3f %+.3f px\n", proj_err.fx_percent, proj_err.fy_percent,
              proj_err.cx_px, proj_err.cy_px);
  std::printf("T_camera_projector %.3f mm %.4f deg\n", T_err.translation_norm_mm, T_err.rotation_deg);
  // Issue 13's limits, or 3x the measured figure where that is tighter (lock-step with fixed
  // seeds: the run is deterministic; measured 2026-12-18, 11 of the 14 poses captured).
  EXPECT_LE(cal.camera_rms_px, 0.15);                   // measured 0.072 (issue: 0.15)
  EXPECT_LE(cal.projector_rms_px, 0.3);                 // measured 0.198 (issue: 0.3)
  EXPECT_LE(cam_err.focal_percent_max_abs, 0.1);        // measured 0.057 % (issue: 0.1 %)
  EXPECT_LE(proj_err.focal_percent_max_abs, 0.1);       // measured 0.056 % (issue: 0.1 %)
  EXPECT_LE(proj_err.principal_point_px_max_abs, 0.7);  // measured 0.231 (issue: 1 px)
  EXPECT_LE(cam_err.principal_point_px_max_abs, 0.36);  // measured 0.120
  EXPECT_LE(T_err.translation_norm_mm, 0.09);           // measured 0.028 (issue: 0.5 mm)
  EXPECT_LE(T_err.rotation_deg, 0.007);                 // measured 0.0023 (issue: 0.05 deg)
  EXPECT_GE(run.result.views, 9);                       // measured 11
  // The files the pipeline reads.
  const auto camera = planar_pose::load_camera_info(dir + "/camera.yaml");
  const auto projector = planar_pose::load_camera_info(dir + "/projector.yaml");
  const auto ext = planar_pose::load_rig_extrinsics(dir + "/camera_projector_extrinsics.yaml");
  EXPECT_NEAR(camera.K(0, 0), cal.camera.K(0, 0), 1e-9);
  EXPECT_NEAR(projector.K(1, 2), cal.projector.K(1, 2), 1e-9);
  EXPECT_TRUE(ext.T_parent_child.isApprox(cal.T_camera_projector, 1e-9));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/report.yaml"));
  EXPECT_EQ(planar_pose::load_camera_info(dir + "/camera.yaml.bak").K(0, 0),
            planar_pose::load_camera_info(kParams + "/calibration/camera.yaml").K(0, 0));
  ASSERT_TRUE(run.result.check.has_value()) << "the stale files were measured before being replaced";
  std::printf("stale files on this run's views: camera %.3f px, projector %.3f px\n", run.result.check->camera_rms_px,
              run.result.check->projector_rms_px);
}

// The sim's true calibration is already in calibration_dir: no run can beat it on views the new
// calibration was not fitted to, so the files are kept (degraded, exit code 0) and not touched.
TEST(SimCalibration, ABetterCalibrationAlreadyThereIsKept) {
  const std::string dir = ::testing::TempDir() + "mpar_sim_calibration_truth_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto rig = sim_rig::SimRig::from_files(kParams + "/scene_planar_wall.yaml", kParams + "/sim_rig_calibrate.yaml");
  const auto& truth = rig->rig().truth;
  calibration::DeviceIntrinsics camera, projector;
  camera.width_px = truth.rgb_camera.width;
  camera.height_px = truth.rgb_camera.height;
  camera.K = truth.rgb_camera.K();
  projector.width_px = truth.projector.width;
  projector.height_px = truth.projector.height;
  projector.K = truth.projector.K();
  ASSERT_TRUE(
      calibration::write_camera_info_yaml(dir + "/camera.yaml", calibration::camera_info_of(camera, "camera")).ok());
  ASSERT_TRUE(
      calibration::write_camera_info_yaml(dir + "/projector.yaml", calibration::camera_info_of(projector, "projector"))
          .ok());
  ASSERT_TRUE(
      calibration::write_rig_extrinsics_yaml(dir + "/camera_projector_extrinsics.yaml", truth.T_camera_projector).ok());
  std::map<std::string, std::string> before;
  for (const char* f : {"camera.yaml", "projector.yaml", "camera_projector_extrinsics.yaml"}) {
    std::ifstream in(dir + "/" + f, std::ios::binary);
    before[f] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  auto settings = sim_settings(dir);
  const auto& poses = rig->rig().trajectory.fixed;
  settings.max_duration_s = static_cast<double>(poses.T_world_anchor.size()) * poses.dwell_s;
  calibration::CalibrationSession session(settings, kShare);
  const SessionRun run = run_session(session, *rig, settings.max_duration_s + 5.0);
  EXPECT_EQ(run.result.outcome.code, Code::degraded) << run.result.outcome.to_string();
  EXPECT_EQ(run.result.exit_code(), 0);
  EXPECT_TRUE(run.result.written_files.empty());
  for (const auto& [f, text] : before) {
    std::ifstream in(dir + "/" + f, std::ios::binary);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), text) << f;
  }
}

// Bad input: each run ends with a code naming what is missing, and a failed run leaves the
// files already in calibration_dir untouched (no write, no backup).
class SimCalibrationBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "mpar_sim_calibration_bad_" + std::to_string(getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    // The files a previous good run left: the shipped calibration.
    for (const char* f : {"camera.yaml", "projector.yaml", "camera_projector_extrinsics.yaml"}) {
      std::filesystem::copy_file(kParams + "/calibration/" + f, dir_ + "/" + f);
      before_[f] = read(dir_ + "/" + f);
    }
  }
  static std::string read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  void expect_files_untouched() {
    for (const auto& [f, text] : before_) {
      EXPECT_EQ(read(dir_ + "/" + f), text) << f << " was overwritten by a failed run";
      EXPECT_FALSE(std::filesystem::exists(dir_ + "/" + f + ".bak")) << f;
    }
  }
  calibration::CalibrationRunSettings settings(double duration_s) {
    auto s = sim_settings(dir_);
    s.max_duration_s = duration_s;
    return s;
  }
  std::string dir_;
  std::map<std::string, std::string> before_;
};

std::vector<Eigen::Isometry3d> good_poses() {
  return {look_at({0.0, -0.2, 1.0}, {0.0, -0.35, 0.0}), look_at({0.4, -0.2, 1.0}, {0.0, -0.35, 0.0}),
          look_at({-0.4, -0.2, 1.0}, {0.0, -0.35, 0.0})};
}

TEST_F(SimCalibrationBadInput, ProjectorOffDecodesNothingAndWritesNothing) {
  auto rig = rig_with_poses(good_poses(), 2.0);
  calibration::CalibrationSession session(settings(6.0), kShare);
  const auto run = run_session(session, *rig, 11.0, /*projector_on=*/false);
  EXPECT_EQ(run.result.outcome.code, Code::insufficient_data) << run.result.outcome.to_string();
  EXPECT_EQ(run.result.views, 0);
  bool said = false;
  for (const auto& line : run.log) said = said || line.find("is the projector on") != std::string::npos;
  EXPECT_TRUE(said) << "a discarded view says the patterns did not decode and what to look at";
  expect_files_untouched();
}

TEST_F(SimCalibrationBadInput, TooFewViewsIsInsufficientData) {
  auto rig = rig_with_poses(good_poses(), 2.0);
  calibration::CalibrationSession session(settings(6.0), kShare);
  const auto run = run_session(session, *rig, 11.0);
  EXPECT_EQ(run.result.views, 3);
  EXPECT_EQ(run.result.outcome.code, Code::insufficient_data) << run.result.outcome.to_string();
  EXPECT_EQ(run.result.exit_code(), 1);
  expect_files_untouched();
}

TEST_F(SimCalibrationBadInput, BoardNotInViewIsNamed) {
  // Looking at the bare wall far right of the poster.
  auto rig = rig_with_poses({look_at({2.5, 0.5, 1.0}, {2.5, 0.4, 0.0})}, 2.0);
  calibration::CalibrationSession session(settings(2.0), kShare);
  const auto run = run_session(session, *rig, 7.0);
  EXPECT_EQ(run.result.outcome.code, Code::insufficient_data) << run.result.outcome.to_string();
  EXPECT_EQ(run.result.views, 0);
  bool said = false;
  for (const auto& line : run.log) said = said || line.find("board not in view") != std::string::npos;
  EXPECT_TRUE(said);
  expect_files_untouched();
}

TEST_F(SimCalibrationBadInput, FrontoParallelViewsAtOneDistanceAreDegenerate) {
  // Six views, the board shifted across the image but never tilted, all at 1 m.
  std::vector<Eigen::Isometry3d> poses;
  for (const double x : {-0.3, 0.0, 0.3})
    for (const double y : {-0.45, -0.25}) poses.push_back(look_at({x, y, 1.0}, {x, y, 0.0}));
  auto rig = rig_with_poses(poses, 2.0);
  auto s = settings(12.0);
  calibration::CalibrationSession session(s, kShare);
  const auto run = run_session(session, *rig, 17.0);
  std::printf("fronto-parallel: %d views, %s\n", run.result.views, run.result.outcome.to_string().c_str());
  EXPECT_GE(run.result.views, 4);
  EXPECT_EQ(run.result.outcome.code, Code::degenerate) << run.result.outcome.to_string();
  expect_files_untouched();
}

TEST_F(SimCalibrationBadInput, ProjectorSizeMismatchEndsTheRun) {
  calibration::CalibrationSession session(settings(6.0), kShare);
  session.set_projector_size(1280, 800);
  ASSERT_TRUE(session.finished());
  EXPECT_EQ(session.result().outcome.code, Code::invalid_input);
  EXPECT_NE(session.result().outcome.detail.find("1280x800"), std::string::npos) << session.result().outcome.detail;
  EXPECT_NE(session.result().outcome.detail.find("gray_code.width_px"), std::string::npos);
  expect_files_untouched();
}

}  // namespace
