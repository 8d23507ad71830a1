// SPDX-License-Identifier: Apache-2.0
// The calibration run's settings: its table (own rows and the nested tables), validation, and
// the session's refusals that need no frames.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <mpar/calibration/calibration_session.hpp>
#include <mpar/testing/readme_parameters.hpp>

namespace mpar::calibration {
namespace {

TEST(CalibrationRun, ReadmeHasTheParameterTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "calibration_run",
                                                        params::markdown_table(calibration_run_parameters())));
}

TEST(CalibrationRun, NestedTablesAreReachableByPrefix) {
  const auto& t = calibration_run_parameters();
  for (const char* name : {"gray_code.skipped_low_bits", "view.local_homography.window_px", "solver.min_views",
                           "coverage.min_views", "check.recalibrate_projector_rms_px", "detector.quad_decimate"}) {
    EXPECT_NE(params::find(t, name), nullptr) << name;
  }
  CalibrationRunSettings s;
  params::find(t, "gray_code.skipped_low_bits")->set(s, params::Value(std::int64_t{3}));
  EXPECT_EQ(s.gray_code.skipped_low_bits, 3);
}

TEST(CalibrationRun, EveryViolationIsNamed) {
  CalibrationRunSettings s;
  s.settle_frames = -1;
  s.gray_code.min_contrast = 0.0;
  s.calibration_dir = "";
  try {
    s.validate("test");
    FAIL() << "invalid settings accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("settle_frames = -1"), std::string::npos) << what;
    EXPECT_NE(what.find("gray_code: "), std::string::npos) << what;
    EXPECT_NE(what.find("calibration_dir"), std::string::npos) << what;
  }
}

TEST(CalibrationRun, CheckWithoutFilesNamesTheMissingFile) {
  CalibrationRunSettings s;
  s.mode = RunMode::check;
  s.tag_map_file = std::string(MPAR_PARAMS_DIR) + "/tag_map_wall.yaml";
  s.calibration_dir = ::testing::TempDir() + "no_such_calibration_dir";
  try {
    CalibrationSession session(s);
    FAIL() << "a check without files started";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("camera.yaml"), std::string::npos) << e.what();
  }
}

TEST(CalibrationRun, BadFramesAreSkippedWithAMessage) {
  CalibrationRunSettings s;
  s.tag_map_file = std::string(MPAR_PARAMS_DIR) + "/tag_map_wall.yaml";
  s.calibration_dir = ::testing::TempDir() + "calibration_run_bad_frames";
  CalibrationSession session(s);
  const auto step = session.on_frame(1, cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)), "mono16");
  EXPECT_EQ(step.show_image, -1);
  ASSERT_EQ(step.messages.size(), 1u);
  EXPECT_EQ(step.messages[0].level, SessionMessage::Level::error);
  const auto wrong = session.on_frame(2, cv::Mat(10, 10, CV_8UC3, cv::Scalar(0)), "mono8");
  ASSERT_EQ(wrong.messages.size(), 0u) << "the same message within message_interval_s is held back";
  EXPECT_FALSE(session.finished());
}

}  // namespace
}  // namespace mpar::calibration
