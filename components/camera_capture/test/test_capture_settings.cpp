// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <mpar/camera_capture/capture_settings.hpp>
#include <mpar/testing/readme_parameters.hpp>

using mpar::camera_capture::capture_node_parameters;
using mpar::camera_capture::capture_parameters;
using mpar::camera_capture::CaptureNodeSettings;
using mpar::camera_capture::CaptureSettings;

namespace {

CaptureSettings valid() {
  CaptureSettings s;
  s.camera_info_file = "params/calibration/camera.yaml";
  return s;
}

bool mentions(const std::vector<std::string>& v, const std::string& key) {
  for (const auto& m : v) {
    if (m.find(key) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST(CaptureSettings, DefaultsNeedOnlyACalibration) {
  EXPECT_TRUE(valid().violations().empty());
  const auto v = CaptureSettings().violations();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_TRUE(mentions(v, "camera_info_file"));
}

TEST(CaptureSettings, ReportsEveryViolationAtOnce) {
  CaptureSettings s;
  s.source = "images";
  s.path = "";
  s.encoding = "rgb16";
  s.width_px = 640;
  s.height_px = 0;
  s.fps = -1.0;
  s.fourcc = "MJPEG";
  s.rate_hz = std::nan("");
  s.frame_id = "";
  const auto v = s.violations();
  EXPECT_EQ(v.size(), 8u);
  for (const char* key : {"path", "encoding", "width_px", "fps", "fourcc", "rate_hz", "camera_info_file", "frame_id"}) {
    EXPECT_TRUE(mentions(v, key)) << key;
  }
  try {
    s.validate("node '/robot/camera_capture'");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("node '/robot/camera_capture'"), std::string::npos) << what;
    for (const auto& m : v) EXPECT_NE(what.find(m), std::string::npos) << what;
  }
}

TEST(CaptureSettings, SourceSpecificRules) {
  CaptureSettings s = valid();
  s.source = "usb";
  EXPECT_TRUE(mentions(s.violations(), "source = \"usb\""));
  s = valid();
  s.device = "";
  EXPECT_TRUE(mentions(s.violations(), "device"));
  s.source = "video";  // a device is not needed for a file
  s.path = "clip.mp4";
  EXPECT_TRUE(s.violations().empty());
  s.width_px = -2;
  s.height_px = 10;
  EXPECT_TRUE(mentions(s.violations(), "width_px = -2: must be [0, 16384]"));
  s = valid();
  s.rate_hz = 0.0;  // unpaced
  s.fps = 0.0;      // device default
  s.width_px = 1920;
  s.height_px = 1080;
  s.fourcc = "MJPG";
  EXPECT_TRUE(s.violations().empty());
  s.rate_hz = 20000.0;
  EXPECT_TRUE(mentions(s.violations(), "rate_hz"));
}

TEST(CaptureSettings, ReadmeTablesAreTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "camera_capture",
                                                        mpar::params::markdown_table(capture_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "camera_capture_node",
                                                        mpar::params::markdown_table(capture_node_parameters())));
}

TEST(CaptureSettings, NamesAreUniqueAndOnlyThePlaybackRateAndReportPeriodAreLive) {
  std::set<std::string> names, live;
  for (const auto& f : capture_parameters()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    if (f.change == mpar::params::Change::live) live.insert(f.name);
  }
  for (const auto& f : capture_node_parameters()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    if (f.change == mpar::params::Change::live) live.insert(f.name);
  }
  EXPECT_EQ(live, (std::set<std::string>{"rate_hz", "report_period_s"}));
  EXPECT_NO_THROW(CaptureNodeSettings{}.validate());
  CaptureNodeSettings n;
  n.report_period_s = -1.0;
  EXPECT_THROW(n.validate(), std::invalid_argument);
}
