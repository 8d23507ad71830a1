#include <gtest/gtest.h>

#include <cmath>

#include <mpar/camera_capture/capture_settings.hpp>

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
  EXPECT_TRUE(mentions(s.violations(), "source 'usb'"));
  s = valid();
  s.device = "";
  EXPECT_TRUE(mentions(s.violations(), "device"));
  s.source = "video";  // a device is not needed for a file
  s.path = "clip.mp4";
  EXPECT_TRUE(s.violations().empty());
  s.width_px = -2;
  s.height_px = 10;
  EXPECT_TRUE(mentions(s.violations(), ">= 0"));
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
