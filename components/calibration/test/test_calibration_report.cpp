// SPDX-License-Identifier: Apache-2.0
// The calibration report of a solved synthetic calibration: the YAML parses back (yaml-cpp) with the
// solver's numbers bit for bit and the errors against the truth, the markdown carries the same
// figures, the chart's bars have the per-view RMS heights, and write_calibration_report writes the
// five files (PNGs of the right sizes) or says which folder it could not write.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "mpar/calibration/calibration_check.hpp"
#include "mpar/calibration/calibration_report.hpp"
#include "synthetic_views.hpp"

namespace mpar::calibration {
namespace {

using testing::board_pose;
using testing::board_view;
using testing::projected_centre;
using testing::synthetic_rig;
using testing::SyntheticRig;

struct Session {
  SyntheticRig rig = synthetic_rig();
  RigSolverInput input;
  RigCalibration calibration;
  Coverage coverage{CoverageSettings{}, 1280, 720, 1920, 1080};
  std::vector<std::string> names;
};

// Twelve views over the projected area at 0.8-1.5 m, tilted up to 40 deg about both axes and
// turned about the normal; noise 0.1 px camera, 0.2 px projector, 10 % of the points missing.
Session solved_session(int view_count = 12) {
  struct P {
    double z, dx, dy, rx, ry, rz;
  };
  const std::vector<P> poses = {
      {0.80, 0.00, 0.00, 30, 0, 0},     {0.90, 0.05, 0.00, -30, 20, 5}, {1.00, -0.05, 0.03, 0, 40, -5},
      {1.10, 0.05, -0.03, 0, -40, 10},  {1.20, 0.00, 0.00, 35, 25, 0},  {1.30, 0.05, 0.02, -35, -25, -10},
      {1.40, -0.05, 0.00, 20, -30, 15}, {1.50, 0.00, 0.00, -20, 30, 0}, {1.00, 0.00, 0.00, 10, 10, 30},
      {1.25, 0.00, 0.00, -40, 0, -20},  {0.85, 0.00, 0.00, 0, 35, 20},  {1.45, 0.00, 0.00, 40, 0, -30},
  };
  Session s;
  std::mt19937 rng(13);
  testing::Noise noise;
  noise.camera_px = 0.1;
  noise.projector_px = 0.2;
  noise.missing_fraction = 0.1;
  noise.rng = &rng;
  s.input.camera_width_px = 1280;
  s.input.camera_height_px = 720;
  s.input.projector_width_px = 1920;
  s.input.projector_height_px = 1080;
  for (int i = 0; i < view_count; ++i) {
    const P& p = poses[static_cast<std::size_t>(i)];
    const Eigen::Vector3d c = projected_centre(s.rig, p.z);
    const Eigen::Isometry3d T = board_pose(c.x() + p.dx, c.y() + p.dy, p.z, p.rx, p.ry, p.rz);
    s.input.views.push_back(board_view(s.rig, T, noise));
    s.coverage.add(s.input.views.back(), &T);
    s.names.push_back("capture_" + std::to_string(i));
  }
  s.calibration = solve_rig_calibration(s.input, RigSolverSettings{});
  return s;
}

CalibrationReportInput report_input(const Session& s) {
  CalibrationReportInput in;
  in.calibration = &s.calibration;
  in.coverage = &s.coverage;
  in.view_names = s.names;
  in.board_name = "synthetic 13 x 9 board, 60 mm";
  in.header = "test_calibration_report\nsecond header line";
  in.camera_truth = &s.rig.camera;
  in.projector_truth = &s.rig.projector;
  in.T_camera_projector_truth = &s.rig.T_camera_projector;
  return in;
}

std::string temp_dir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "mpar_report_XXXXXX").string();
  const char* made = mkdtemp(pattern.data());
  return made ? std::string(made) : std::string();
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(CalibrationReport, YamlParsesBackWithTheNumbers) {
  const Session s = solved_session();
  ASSERT_TRUE(s.calibration.outcome.ok()) << s.calibration.outcome.to_string();
  const RigCalibration& c = s.calibration;
  const std::string text = calibration_report_yaml(report_input(s));
  const YAML::Node y = YAML::Load(text);
  EXPECT_EQ(text.rfind("# test_calibration_report\n# second header line\n", 0), 0u);
  EXPECT_EQ(y["outcome"]["code"].as<std::string>(), "ok");
  EXPECT_EQ(y["views_total"].as<int>(), 12);
  EXPECT_EQ(y["views_used"].as<int>(), 12);
  EXPECT_EQ(y["iterations"].as<int>(), c.iterations);
  // Numbers are written so that they read back to the same double.
  EXPECT_EQ(y["rms_px"]["camera"].as<double>(), c.camera_rms_px);
  EXPECT_EQ(y["rms_px"]["projector"].as<double>(), c.projector_rms_px);
  EXPECT_EQ(y["rms_px"]["overall"].as<double>(), c.rms_px);
  EXPECT_EQ(y["normal_conditioning"].as<double>(), c.normal_conditioning);
  ASSERT_EQ(y["views"].size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const YAML::Node v = y["views"][i];
    EXPECT_EQ(v["index"].as<std::size_t>(), i);
    EXPECT_EQ(v["name"].as<std::string>(), s.names[i]);
    EXPECT_TRUE(v["used"].as<bool>());
    EXPECT_EQ(v["camera_points"].as<int>(), c.views[i].camera_points);
    EXPECT_EQ(v["projector_rms_px"].as<double>(), c.views[i].projector_rms_px);
    EXPECT_EQ(v["camera_rms_px"].as<double>(), c.views[i].camera_rms_px);
  }
  for (const auto& [key, device, sigma] :
       {std::tuple{"camera", &c.camera, &c.camera_sigma}, std::tuple{"projector", &c.projector, &c.projector_sigma}}) {
    const YAML::Node d = y[key];
    EXPECT_EQ(d["width_px"].as<int>(), device->width_px);
    EXPECT_EQ(d["fx_px"]["value"].as<double>(), device->K(0, 0));
    EXPECT_EQ(d["fy_px"]["value"].as<double>(), device->K(1, 1));
    EXPECT_EQ(d["cx_px"]["value"].as<double>(), device->K(0, 2));
    EXPECT_EQ(d["cy_px"]["value"].as<double>(), device->K(1, 2));
    EXPECT_EQ(d["fx_px"]["sigma"].as<double>(), sigma->fx_px);
    EXPECT_EQ(d["cy_px"]["sigma"].as<double>(), sigma->cy_px);
    EXPECT_GT(sigma->fx_px, 0.0);
    EXPECT_EQ(d["k1"]["value"].as<double>(), device->D[0]);
    EXPECT_EQ(d["k3"]["sigma"].as<double>(), sigma->D[4]);
    EXPECT_EQ(d["distortion_model"].as<std::string>(), "plumb_bob");
  }
  const YAML::Node t = y["T_camera_projector"];
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(t["translation_m"][i].as<double>(), c.T_camera_projector.translation()[i]);
    EXPECT_EQ(t["translation_sigma_m"][i].as<double>(), c.translation_sigma_m[i]);
    EXPECT_EQ(t["rotation_vector_sigma_rad"][i].as<double>(), c.rotation_sigma_rad[i]);
  }
  const Eigen::Quaterniond q(t["rotation_xyzw"][3].as<double>(), t["rotation_xyzw"][0].as<double>(),
                             t["rotation_xyzw"][1].as<double>(), t["rotation_xyzw"][2].as<double>());
  EXPECT_LT(Eigen::AngleAxisd(q.toRotationMatrix().transpose() * c.T_camera_projector.linear()).angle(), 1e-12);
  EXPECT_EQ(y["coverage"]["camera"].as<double>(), s.coverage.camera_coverage());
  EXPECT_EQ(y["coverage"]["projector"].as<double>(), s.coverage.projector_coverage());
  EXPECT_EQ(y["coverage"]["views"].as<int>(), 12);
  EXPECT_EQ(y["coverage"]["enough"].as<bool>(), s.coverage.enough());
  EXPECT_EQ(y["coverage"]["next_need"].as<std::string>(), coverage_need_name(s.coverage.next_need()));

  // Errors against the truth, recomputed here from the solve.
  const YAML::Node e = y["errors_vs_truth"];
  const double fx_percent = 100.0 * (c.camera.K(0, 0) / s.rig.camera.K(0, 0) - 1.0);
  EXPECT_NEAR(e["camera"]["fx_percent"].as<double>(), fx_percent, 1e-12);
  const double projector_c_px = std::max(std::abs(c.projector.K(0, 2) - s.rig.projector.K(0, 2)),
                                         std::abs(c.projector.K(1, 2) - s.rig.projector.K(1, 2)));
  EXPECT_NEAR(e["projector"]["principal_point_px_max_abs"].as<double>(), projector_c_px, 1e-12);
  const double t_mm = 1000.0 * (c.T_camera_projector.translation() - s.rig.T_camera_projector.translation()).norm();
  EXPECT_NEAR(e["T_camera_projector"]["translation_mm"].as<double>(), t_mm, 1e-9);
  const double focal_camera = e["camera"]["focal_percent_max_abs"].as<double>();
  const double focal_projector = e["projector"]["focal_percent_max_abs"].as<double>();
  const double rotation_deg = e["T_camera_projector"]["rotation_deg"].as<double>();
  std::printf(
      "report: RMS camera %.4f projector %.4f px; errors f camera %.4f %% projector %.4f %%, projector c %.3f px, T "
      "%.4f mm %.5f deg; coverage camera %.3f projector %.3f\n",
      c.camera_rms_px, c.projector_rms_px, focal_camera, focal_projector, projector_c_px, t_mm, rotation_deg,
      s.coverage.camera_coverage(), s.coverage.projector_coverage());
  // The solve itself is the rig solver test's business; here only that the figures are the
  // plausible ones (measured: f 0.0099 % / 0.0163 %, projector c 0.40 px, T 0.172 mm 0.032 deg).
  EXPECT_LT(focal_camera, 0.1);
  EXPECT_LT(focal_projector, 0.1);
  EXPECT_LT(projector_c_px, 2.0);
  EXPECT_LT(t_mm, 0.5);
  EXPECT_LT(rotation_deg, 0.1);
}

TEST(CalibrationReport, ChecksOfTheExistingFilesAreReported) {
  // The truth measured on the session's views (the comparison before replacing the files).
  const Session s = solved_session();
  ASSERT_TRUE(s.calibration.outcome.ok());
  const CalibrationCheck check =
      check_calibration(s.rig.camera, s.rig.projector, s.rig.T_camera_projector, s.input.views, CheckSettings{});
  ASSERT_TRUE(check.outcome.ok()) << check.outcome.to_string();
  CalibrationReportInput in = report_input(s);
  in.check = &check;
  const YAML::Node k = YAML::Load(calibration_report_yaml(in))["check"];
  EXPECT_EQ(k["outcome"]["code"].as<std::string>(), "ok");
  EXPECT_EQ(k["views_used"].as<int>(), check.views_used);
  EXPECT_EQ(k["camera_rms_px"].as<double>(), check.camera_rms_px);
  EXPECT_EQ(k["projector_rms_px"].as<double>(), check.projector_rms_px);
  EXPECT_EQ(k["recalibrate"].as<bool>(), check.recalibrate);
  EXPECT_EQ(k["advice"].as<std::string>(), check.advice);
  ASSERT_EQ(k["views"].size(), check.views.size());
  EXPECT_EQ(k["views"][3]["projector_rms_px"].as<double>(), check.views[3].projector_rms_px);
  // For comparison (printed): the new calibration through the same check. A solve's own RMS is
  // lower than a check of the same calibration (it fits board poses to both devices jointly).
  const CalibrationCheck fresh = check_calibration(s.calibration.camera, s.calibration.projector,
                                                   s.calibration.T_camera_projector, s.input.views, CheckSettings{});
  std::printf(
      "check on the session's views: truth camera %.4f px, projector %.4f px; the new calibration %.4f / %.4f px "
      "(its solve RMS %.4f / %.4f)\n",
      check.camera_rms_px, check.projector_rms_px, fresh.camera_rms_px, fresh.projector_rms_px,
      s.calibration.camera_rms_px, s.calibration.projector_rms_px);
  char rms[48];
  std::snprintf(rms, sizeof(rms), "| projector RMS | %.4f px |", check.projector_rms_px);
  EXPECT_NE(calibration_report_markdown(in).find(rms), std::string::npos) << rms;
}

TEST(CalibrationReport, MarkdownCarriesTheFigures) {
  const Session s = solved_session();
  ASSERT_TRUE(s.calibration.outcome.ok()) << s.calibration.outcome.to_string();
  const std::string md = calibration_report_markdown(report_input(s));
  char rms[32];
  std::snprintf(rms, sizeof(rms), "| %.4f px |", s.calibration.projector_rms_px);
  EXPECT_NE(md.find(rms), std::string::npos) << rms;
  char fx[64];
  std::snprintf(fx, sizeof(fx), "| fx (px) | %.3f | %.3f | %.3f |", s.calibration.projector.K(0, 0),
                s.calibration.projector_sigma.fx_px, s.rig.projector.K(0, 0));
  EXPECT_NE(md.find(fx), std::string::npos) << fx;
  for (const auto& name : s.names) EXPECT_NE(md.find("| " + name + " |"), std::string::npos) << name;
  for (const char* image : {"(per_view_rms.png)", "(coverage_camera.png)", "(coverage_projector.png)"}) {
    EXPECT_NE(md.find(image), std::string::npos) << image;
  }
}

TEST(CalibrationReport, ChartBarsHaveThePerViewHeights) {
  Session s = solved_session();
  ASSERT_TRUE(s.calibration.outcome.ok());
  s.calibration.views[4].used = false;  // shown as a cross, no bars
  const cv::Mat chart = per_view_rms_chart(s.calibration);
  ASSERT_EQ(chart.size(), per_view_rms_chart_size(12));
  const RmsChartLayout layout = per_view_rms_chart_layout(s.calibration);
  const double px_per_unit = (layout.bottom_px - layout.top_px) / layout.scale_max_px;
  EXPECT_GT(layout.scale_max_px, 0.0);
  for (int i = 0; i < 12; ++i) {
    const ViewResult& v = s.calibration.views[static_cast<std::size_t>(i)];
    const int x0 = layout.left_px + i * layout.slot_px + (layout.slot_px - 2 * layout.bar_px) / 2;
    for (int b = 0; b < 2; ++b) {
      const int x = x0 + b * layout.bar_px + layout.bar_px / 2;
      const cv::Vec3b colour = b == 0 ? kRmsChartCameraColour : kRmsChartProjectorColour;
      int height = 0;  // in the chart area (the legend above it has the same colours)
      for (int y = layout.top_px; y <= layout.bottom_px; ++y) height += chart.at<cv::Vec3b>(y, x) == colour;
      const double rms = b == 0 ? v.camera_rms_px : v.projector_rms_px;
      const int expected = v.used ? static_cast<int>(std::lround(rms * px_per_unit)) : 0;
      EXPECT_NEAR(height, expected, 1) << "view " << i << (b == 0 ? " camera" : " projector");
    }
  }
}

TEST(CalibrationReport, WritesTheFiles) {
  const Session s = solved_session();
  const std::string dir = temp_dir();
  ASSERT_FALSE(dir.empty());
  const std::string report_dir = dir + "/report";  // made by the writer
  const CalibrationReportInput in = report_input(s);
  const Outcome o = write_calibration_report(report_dir, in);
  ASSERT_TRUE(o.ok()) << o.to_string();
  EXPECT_EQ(read(report_dir + "/report.yaml"), calibration_report_yaml(in));
  EXPECT_EQ(read(report_dir + "/report.md"), calibration_report_markdown(in));
  const cv::Mat camera = cv::imread(report_dir + "/coverage_camera.png", cv::IMREAD_COLOR);
  const cv::Mat projector = cv::imread(report_dir + "/coverage_projector.png", cv::IMREAD_COLOR);
  const cv::Mat chart = cv::imread(report_dir + "/per_view_rms.png", cv::IMREAD_COLOR);
  EXPECT_EQ(camera.size(), cv::Size(1280, 720));
  EXPECT_EQ(projector.size(), cv::Size(1920, 1080));
  EXPECT_EQ(chart.size(), per_view_rms_chart_size(12));
  // PNG is lossless: the decoded images are the drawn ones.
  EXPECT_EQ(cv::norm(camera, s.coverage.camera_image(), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(chart, per_view_rms_chart(s.calibration), cv::NORM_INF), 0.0);
  // Five files, no temp file left; a second report keeps the first as .bak.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(report_dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 5);
  ASSERT_TRUE(write_calibration_report(report_dir, in).ok());
  EXPECT_TRUE(std::filesystem::exists(report_dir + "/report.yaml.bak"));
  std::filesystem::remove_all(dir);
}

TEST(CalibrationReport, FailuresAreReportedNotThrown) {
  const Session s = solved_session();
  const std::string dir = temp_dir();
  ASSERT_FALSE(dir.empty());
  // A folder below a regular file cannot be made: internal_error naming it.
  const std::string file = dir + "/a_file";
  std::ofstream(file) << "x";
  const std::string below = file + "/report";
  const Outcome o = write_calibration_report(below, report_input(s));
  EXPECT_EQ(o.code, Code::internal_error) << o.to_string();
  EXPECT_NE(o.detail.find(below), std::string::npos) << o.detail;
  // No calibration: invalid_input, nothing written (the folder is not even made).
  CalibrationReportInput none = report_input(s);
  none.calibration = nullptr;
  EXPECT_EQ(write_calibration_report(dir + "/none", none).code, Code::invalid_input);
  EXPECT_FALSE(std::filesystem::exists(dir + "/none"));
  EXPECT_EQ(YAML::Load(calibration_report_yaml(none))["outcome"]["code"].as<std::string>(), "invalid_input");
  std::filesystem::remove_all(dir);
}

TEST(CalibrationReport, FailedSolveIsReportedWithItsOutcome) {
  // Two views: the solver refuses (insufficient_data); the report says so and keeps the counts.
  Session s = solved_session(2);
  ASSERT_EQ(s.calibration.outcome.code, Code::insufficient_data);
  CalibrationReportInput in = report_input(s);
  in.coverage = nullptr;
  in.camera_truth = nullptr;
  in.projector_truth = nullptr;
  in.T_camera_projector_truth = nullptr;
  const YAML::Node y = YAML::Load(calibration_report_yaml(in));
  EXPECT_FALSE(y["check"]);  // only when given
  EXPECT_EQ(y["outcome"]["code"].as<std::string>(), "insufficient_data");
  EXPECT_EQ(y["outcome"]["detail"].as<std::string>(), s.calibration.outcome.detail);
  EXPECT_EQ(y["views_total"].as<int>(), 2);
  EXPECT_TRUE(y["coverage"].IsNull());
  EXPECT_FALSE(y["errors_vs_truth"]);
  // Non-finite values are written as YAML's .nan / .inf and read back as such.
  s.calibration.projector_sigma.fx_px = std::nan("");
  s.calibration.camera_rms_px = INFINITY;
  const YAML::Node z = YAML::Load(calibration_report_yaml(in));
  EXPECT_TRUE(std::isnan(z["projector"]["fx_px"]["sigma"].as<double>()));
  EXPECT_TRUE(std::isinf(z["rms_px"]["camera"].as<double>()));
  // Without a coverage, no coverage images.
  const std::string dir = temp_dir();
  ASSERT_TRUE(write_calibration_report(dir, in).ok());
  EXPECT_TRUE(std::filesystem::exists(dir + "/per_view_rms.png"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/coverage_camera.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mpar::calibration
