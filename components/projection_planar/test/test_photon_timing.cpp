// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <mpar/projection_planar/photon_timing.hpp>

namespace mpar::projection_planar {
namespace {

TEST(PhotonTiming, TheMiddleOfTheIntervalAfterTheDisplayLatency) {
  PhotonTimingSettings s;
  s.publish_to_photon_s = 0.025;
  // Real time: the node's clock at publish is later than the stamp plus the minimum.
  PhotonTime t = expected_photon_time(s, 10.0, 10.018, 1.0 / 30.0);
  EXPECT_DOUBLE_EQ(t.published_s, 10.018);
  EXPECT_DOUBLE_EQ(t.first_light_s, 10.043);
  EXPECT_NEAR(t.middle_s, 10.043 + 1.0 / 60.0, 1e-12);
  // Lock-step: now() is the step time (the stamp); the modelled pipeline latency wins.
  s.min_pipeline_latency_s = 0.020;
  t = expected_photon_time(s, 10.0, 10.0, 0.04);
  EXPECT_DOUBLE_EQ(t.published_s, 10.020);
  EXPECT_NEAR(t.middle_s, 10.020 + 0.025 + 0.020, 1e-12);
}

TEST(PhotonTiming, FrameIntervalIsTheMedianOfStampSteps) {
  FrameIntervalEstimator e(0.05);
  EXPECT_DOUBLE_EQ(e.interval_s(), 0.05);  // nothing yet: the fallback
  double t = 0.0;
  for (int i = 0; i < 20; ++i) {
    e.add(t);
    t += (i == 7) ? 2.0 / 30.0 : 1.0 / 30.0;  // one dropped frame does not move the median
  }
  EXPECT_NEAR(e.interval_s(), 1.0 / 30.0, 1e-12);
  e.add(t - 1.0);  // a stamp going back is not a step
  EXPECT_NEAR(e.interval_s(), 1.0 / 30.0, 1e-12);
  e.reset();
  EXPECT_DOUBLE_EQ(e.interval_s(), 0.05);
}

TEST(PhotonTiming, SettingsRulesAreNamed) {
  PhotonTimingSettings s;
  s.publish_to_photon_s = -0.01;
  try {
    s.validate("test");
    FAIL() << "accepted a negative latency";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("publish_to_photon_s"), std::string::npos) << e.what();
  }
  s = PhotonTimingSettings{};
  s.mode = PredictionMode::odometry;
  s.base_frame.clear();
  EXPECT_THROW(s.validate("test"), std::invalid_argument);
}

TEST(PhotonTiming, LatencyFileIsReadStrictly) {
  const std::string file = ::testing::TempDir() + "/latency_test.yaml";
  {
    std::ofstream out(file);
    out << "# written by latency_calibration\npublish_to_photon_s: 0.0415\nstd_s: 0.0012\n";
  }
  EXPECT_DOUBLE_EQ(load_publish_to_photon_s(file), 0.0415);
  {
    std::ofstream out(file);
    out << "std_s: 0.0012\n";
  }
  EXPECT_THROW(load_publish_to_photon_s(file), std::runtime_error);
  {
    std::ofstream out(file);
    out << "publish_to_photon_s: .nan\n";
  }
  EXPECT_THROW(load_publish_to_photon_s(file), std::runtime_error);
  EXPECT_THROW(load_publish_to_photon_s(file + ".missing"), std::runtime_error);
  std::remove(file.c_str());
}

}  // namespace
}  // namespace mpar::projection_planar
