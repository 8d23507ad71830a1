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

#include <opencv2/imgproc.hpp>

#include <mpar/calibration/calibration_report.hpp>
#include <mpar/calibration/calibration_session.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

namespace {

using namespace mpar;

const std::string kParams = MPAR_PARAMS_DIR;

// The settings of params/sim_calibrate.yaml's calibration node (test_shipped_params builds the
// node from that file; here the core gets the same values).
calibration::CalibrationRunSettings sim_settings(const std::string& dir) {
  calibration::CalibrationRunSettings s;
  s.tag_map_file = kParams + "/tag_map_wall.yaml";
  s.calibration_dir = dir;
  s.gray_code.skipped_low_bits = 2;
  s.view.local_homography.outlier_threshold_px = 3.0;
  s.detector.quad_decimate = 2.0;
  s.detector.adaptive_decimation = false;
  s.detector.quad_sigma_px = 0.8;
  s.detector.min_white_black_diff = 5;
  return s;
}

struct SessionRun {
  calibration::SessionResult result;
  int frames = 0;
  double sim_s = 0.0;
  double wall_s = 0.0;
  std::vector<std::string> log;
};

SessionRun run_session(calibration::CalibrationSession& session, sim_rig::SimRig& rig, double max_sim_s) {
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
    if (step.show_image >= 0) {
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
  std::filesystem::create_directories(dir);
  // MPAR_SIM_CALIBRATION_RIG: another rig file, for experiments with the sim's settings.
  const char* rig_file = std::getenv("MPAR_SIM_CALIBRATION_RIG");
  auto rig = sim_rig::SimRig::from_files(kParams + "/scene_planar_wall.yaml",
                                         rig_file ? rig_file : kParams + "/sim_rig_calibrate.yaml");
  // The run ends with the pose set (the sim then holds the last pose).
  auto settings = sim_settings(dir);
  const auto& poses = rig->rig().trajectory.fixed;
  settings.max_duration_s = static_cast<double>(poses.T_world_anchor.size()) * poses.dwell_s;
  calibration::CalibrationSession session(settings);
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
  // Issue 13's limits.
  EXPECT_LE(cal.camera_rms_px, 0.15);
  EXPECT_LE(cal.projector_rms_px, 0.3);
  EXPECT_LE(cam_err.focal_percent_max_abs, 0.1);
  EXPECT_LE(proj_err.focal_percent_max_abs, 0.1);
  EXPECT_LE(proj_err.principal_point_px_max_abs, 1.0);
  EXPECT_LE(T_err.translation_norm_mm, 0.5);
  EXPECT_LE(T_err.rotation_deg, 0.05);
  // The files the pipeline reads.
  const auto camera = planar_pose::load_camera_info(dir + "/camera.yaml");
  const auto projector = planar_pose::load_camera_info(dir + "/projector.yaml");
  const auto ext = planar_pose::load_rig_extrinsics(dir + "/camera_projector_extrinsics.yaml");
  EXPECT_NEAR(camera.K(0, 0), cal.camera.K(0, 0), 1e-9);
  EXPECT_NEAR(projector.K(1, 2), cal.projector.K(1, 2), 1e-9);
  EXPECT_TRUE(ext.T_parent_child.isApprox(cal.T_camera_projector, 1e-9));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report/report.yaml"));
}

}  // namespace
