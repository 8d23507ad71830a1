// SPDX-License-Identifier: Apache-2.0
// bringup/sim_calibrate.launch.yaml end to end, through topics: the sim rig node and the
// calibration node in one container, in lock-step; then the same launch in check mode measures
// the files it wrote (within limits), and a copy whose rig transform was bumped by 0.5 deg
// (recalibrate). The estimated calibration is compared with the sim's true one, and then used:
// the planar and the corner closed loops and experiment 3 measured by the camera run with it (the
// sim tells the pipeline the written files instead of its given calibration; it still renders
// with the true one).
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <mpar/calibration/calibration_files.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/sim_rig/rig.hpp>

#include "../support/closed_loop.hpp"

namespace {

using namespace mpar;
namespace rt = mpar::rt;
using mpar_test::read_csv;
using mpar_test::Row;
using mpar_test::run_launch;
using mpar_test::slurp;
using mpar_test::spawn_process;
using mpar_test::wait_process;

const std::string kLaunch = std::string(MPAR_BRINGUP_DIR) + "/sim_calibrate.launch.yaml";

TEST(SimCalibrateLaunch, CalibratesThenChecksTheFilesAndFlagsABumpedRig) {
  const std::string dir = ::testing::TempDir() + "sim_calibrate_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run_launch({kLaunch, "calibration_dir:=" + dir, "ns:=/calibrate_test"}, log, 500), 0) << slurp(log);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("calibration through topics: %.1f s wall time\n", wall_s);
  const std::string text = slurp(log);
  ASSERT_NE(text.find("calibration run ended: ok"), std::string::npos) << text;

  const auto camera = planar_pose::load_camera_info(dir + "/camera.yaml");
  const auto projector = planar_pose::load_camera_info(dir + "/projector.yaml");
  const auto ext = planar_pose::load_rig_extrinsics(dir + "/camera_projector_extrinsics.yaml");
  const auto truth = sim_rig::load_rig(std::string(MPAR_PARAMS_DIR) + "/sim_rig_calibrate.yaml").truth;
  const double cam_f = 100.0 * std::max(std::abs(camera.K(0, 0) / truth.rgb_camera.fx - 1.0),
                                        std::abs(camera.K(1, 1) / truth.rgb_camera.fy - 1.0));
  const double proj_f = 100.0 * std::max(std::abs(projector.K(0, 0) / truth.projector.fx - 1.0),
                                         std::abs(projector.K(1, 1) / truth.projector.fy - 1.0));
  const double proj_c =
      std::max(std::abs(projector.K(0, 2) - truth.projector.cx), std::abs(projector.K(1, 2) - truth.projector.cy));
  const double t_mm = 1000.0 * (ext.T_parent_child.translation() - truth.T_camera_projector.translation()).norm();
  const double r_deg =
      Eigen::AngleAxisd(truth.T_camera_projector.linear().transpose() * ext.T_parent_child.linear()).angle() * 180.0 /
      M_PI;
  std::printf("vs truth: camera f %.4f %%, projector f %.4f %%, projector c %.3f px, T %.3f mm %.4f deg\n", cam_f,
              proj_f, proj_c, t_mm, r_deg);
  // Issue 13's limits, or 3x the measured figure where tighter (lock-step: deterministic up to thread timing).
  EXPECT_LE(cam_f, 0.1);    // measured 0.036 %
  EXPECT_LE(proj_f, 0.1);   // measured 0.034 %
  EXPECT_LE(proj_c, 0.45);  // measured 0.135 px (issue: 1 px)
  EXPECT_LE(t_mm, 0.08);    // measured 0.025 mm (issue: 0.5 mm)
  EXPECT_LE(r_deg, 0.008);  // measured 0.0026 deg (issue: 0.05 deg)
  const YAML::Node report = YAML::LoadFile(dir + "/report/report.yaml");
  EXPECT_LE(report["rms_px"]["camera"].as<double>(), 0.15);    // measured 0.073 (issue: 0.15)
  EXPECT_LE(report["rms_px"]["projector"].as<double>(), 0.3);  // measured 0.199 (issue: 0.3)
  for (const char* png : {"coverage_camera.png", "coverage_projector.png", "per_view_rms.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/report/" + png)) << png;

  // Check mode with the files just written: within limits.
  ASSERT_EQ(run_launch({kLaunch, "calibration_dir:=" + dir, "mode:=check", "ns:=/calibrate_test"}, log, 300), 0)
      << slurp(log);
  YAML::Node check = YAML::LoadFile(dir + "/report/check.yaml");
  EXPECT_FALSE(check["recalibrate"].as<bool>()) << slurp(dir + "/report/check.yaml");
  const double good_projector_rms = check["projector_rms_px"].as<double>();
  std::printf("check of the new files: camera %.3f px, projector %.3f px\n", check["camera_rms_px"].as<double>(),
              good_projector_rms);

  // A bumped rig: the projector turned by 0.5 deg about the camera's y axis.
  const std::string bumped = dir + "_bumped";
  std::filesystem::create_directories(bumped);
  for (const char* f : {"camera.yaml", "projector.yaml"})
    std::filesystem::copy_file(dir + "/" + f, bumped + "/" + f, std::filesystem::copy_options::overwrite_existing);
  Eigen::Isometry3d T = ext.T_parent_child;
  T.linear() = Eigen::AngleAxisd(0.5 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() * T.linear();
  ASSERT_TRUE(calibration::write_rig_extrinsics_yaml(bumped + "/camera_projector_extrinsics.yaml", T).ok());
  ASSERT_EQ(run_launch({kLaunch, "calibration_dir:=" + bumped, "mode:=check", "ns:=/calibrate_test"}, log, 300), 0)
      << slurp(log);
  check = YAML::LoadFile(bumped + "/report/check.yaml");
  EXPECT_TRUE(check["recalibrate"].as<bool>()) << slurp(bumped + "/report/check.yaml");
  std::printf("check of the bumped files: projector %.3f px\n", check["projector_rms_px"].as<double>());
  EXPECT_GT(check["projector_rms_px"].as<double>(), 3.0 * good_projector_rms);

  // The closed loops with the estimated calibration (issue 13: planar median <= 1.0 mm, p95 <=
  // 2.5 mm over 90-140 cm and -40..+40 deg; corner median <= 1.5 mm).
  const std::string planar = dir + "_planar";
  ASSERT_EQ(run_launch({std::string(MPAR_BRINGUP_DIR) + "/sim_planar.launch.yaml", "frames:=324",
                        "output_dir:=" + planar, "calibration_dir:=" + dir, "ns:=/calibrate_test"},
                       log, 600),
            0)
      << slurp(log);
  ASSERT_NE(slurp(log).find("telling the pipeline the calibration in " + dir), std::string::npos) << slurp(log);
  const auto planar_table = read_csv(planar + "/projection_error.csv");
  ASSERT_EQ(planar_table.count("pose/tracking"), 1u) << slurp(log);
  const Row refined = planar_table.at("pose/tracking").at("all/all");
  std::printf("planar closed loop, estimated calibration: median %.3f mm, p95 %.3f mm (%zu points)\n",
              refined.median_mm, refined.p95_mm, static_cast<std::size_t>(refined.points));
  EXPECT_GT(refined.points, 1000u);
  EXPECT_LE(refined.median_mm, 0.4);  // measured 0.134 (issue: 1.0; the true calibration gives 0.108)
  EXPECT_LE(refined.p95_mm, 0.9);     // measured 0.291 (issue: 2.5; the true calibration gives 0.281)

  const std::string corner = dir + "_corner";
  ASSERT_EQ(run_launch({std::string(MPAR_BRINGUP_DIR) + "/sim_corner.launch.yaml", "output_dir:=" + corner,
                        "calibration_dir:=" + dir, "ns:=/calibrate_test"},
                       log, 600),
            0)
      << slurp(log);
  const auto corner_table = read_csv(corner + "/projection_error.csv");
  ASSERT_EQ(corner_table.count("pose/tracking"), 1u) << slurp(log);
  const Row icp = corner_table.at("pose/tracking").at("all/all");
  std::printf("corner closed loop, estimated calibration: median %.3f mm, p95 %.3f mm (%zu points)\n", icp.median_mm,
              icp.p95_mm, static_cast<std::size_t>(icp.points));
  EXPECT_GT(icp.points, 300u);    // measured 437
  EXPECT_LE(icp.median_mm, 0.6);  // measured 0.190 (issue: 1.5; the true calibration gives 0.138)
  EXPECT_LE(icp.p95_mm, 1.5);     // measured 0.498

  // Experiment 3 measured by the camera on the estimated calibration (issue 14: the experiments
  // with the true, the given and the estimated calibration): the check CSV's camera-measured
  // median of the dots and tag corners, and its agreement with the simulator's truth.
  const std::string exp3 = dir + "_experiment3";
  ASSERT_EQ(run_launch({std::string(MPAR_BRINGUP_DIR) + "/experiment3.launch.yaml", "output_dir:=" + exp3,
                        "calibration_dir:=" + dir, "run_label:=estimated", "ns:=/calibrate_test"},
                       log, 600),
            0)
      << slurp(log);
  std::vector<double> measured_mm, difference_mm;
  std::string bad_rows;
  for (const auto& r : mpar_test::read_csv_rows(exp3 + "/projection_check.csv", bad_rows)) {
    if (r.at("error_mm").empty() || r.at("truth_error_mm").empty()) continue;
    measured_mm.push_back(std::stod(r.at("error_mm")));
    difference_mm.push_back(std::hypot(std::stod(r.at("error_x_mm")) - std::stod(r.at("truth_error_x_mm")),
                                       std::stod(r.at("error_y_mm")) - std::stod(r.at("truth_error_y_mm"))));
  }
  EXPECT_TRUE(bad_rows.empty()) << bad_rows;
  ASSERT_GT(measured_mm.size(), 500u) << slurp(log);
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "experiment 3, estimated calibration: %zu marks measured, camera median %.3f mm, |camera - truth| "
      "%.3f mm\n",
      measured_mm.size(), median(measured_mm), median(difference_mm));
  EXPECT_LE(median(measured_mm), 1.0);    // measured 0.201 (the bound)
  EXPECT_LE(median(difference_mm), 0.3);  // measured 0.256 (the bound)
}

// mpar_calibrate itself, in its own process next to a sim_rig process (DDS between them), with
// the bringup's parameter file: --check exits 0 on the true calibration and 3 on a bumped one.
int check_with_mpar_calibrate(const std::string& dir, const std::string& log) {
  const std::string params = std::string(MPAR_PARAMS_DIR) + "/sim_calibrate.yaml";
  const std::string bin = rt::executable_dir();
  const pid_t sim =
      spawn_process(bin + "/sim_rig", {"--ros-args", "--params-file", params, "-r", "__ns:=/cli_test"}, log + ".sim");
  const pid_t cal =
      spawn_process(bin + "/mpar_calibrate",
                    {"--check", "--dir", dir, "--ros-args", "--params-file", params, "-r", "__ns:=/cli_test"}, log);
  const int code = wait_process(cal, 300);
  kill(sim, SIGINT);
  wait_process(sim, 30);
  return code;
}

TEST(MparCalibrate, CheckExitsZeroOnTheTrueCalibrationAndThreeOnABumpedRig) {
  const std::string dir = ::testing::TempDir() + "mpar_calibrate_cli_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  const auto truth = sim_rig::load_rig(std::string(MPAR_PARAMS_DIR) + "/sim_rig_calibrate.yaml").truth;
  calibration::DeviceIntrinsics camera, projector;
  camera.width_px = truth.rgb_camera.width;
  camera.height_px = truth.rgb_camera.height;
  camera.K = truth.rgb_camera.K();
  projector.width_px = truth.projector.width;
  projector.height_px = truth.projector.height;
  projector.K = truth.projector.K();
  auto write_all = [&](const std::string& d, const Eigen::Isometry3d& T) {
    std::filesystem::create_directories(d);
    ASSERT_TRUE(
        calibration::write_camera_info_yaml(d + "/camera.yaml", calibration::camera_info_of(camera, "camera")).ok());
    ASSERT_TRUE(
        calibration::write_camera_info_yaml(d + "/projector.yaml", calibration::camera_info_of(projector, "projector"))
            .ok());
    ASSERT_TRUE(calibration::write_rig_extrinsics_yaml(d + "/camera_projector_extrinsics.yaml", T).ok());
  };
  write_all(dir, truth.T_camera_projector);
  const std::string log = dir + ".log";
  EXPECT_EQ(check_with_mpar_calibrate(dir, log), 0) << slurp(log) << slurp(log + ".sim");
  Eigen::Isometry3d bumped = truth.T_camera_projector;
  bumped.linear() =
      Eigen::AngleAxisd(0.5 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix() * bumped.linear();
  write_all(dir + "_bumped", bumped);
  EXPECT_EQ(check_with_mpar_calibrate(dir + "_bumped", log), 3) << slurp(log) << slurp(log + ".sim");
  EXPECT_NE(slurp(log).find("recalibrate"), std::string::npos) << slurp(log);
}

}  // namespace
