// SPDX-License-Identifier: Apache-2.0
// The sequencer: a lead-in, holds in [min, max], dithers in [0, publish_dither_s), the count of
// flips, the end, and the same run for the same seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "mpar/latency_calibration/latency_calibration.hpp"

namespace mpar::latency_calibration {
namespace {

struct Trace {
  std::vector<int> flip_frames;
  std::vector<double> delays;
  std::vector<Level> levels;
  int frames = 0;
};

Trace trace(const LatencySettings& s) {
  FlipSequencer seq(s);
  Trace t;
  for (int k = 0; k < 100000; ++k) {
    const SequencerStep step = seq.on_frame();
    if (step.finished) break;
    ++t.frames;
    if (step.flip) {
      t.flip_frames.push_back(k);
      t.delays.push_back(step.publish_delay_s);
      t.levels.push_back(step.level);
      EXPECT_EQ(step.measured, k > 0);
    }
  }
  return t;
}

TEST(FlipSequencer, HoldsDithersAndEnds) {
  LatencySettings s;
  s.flips = 30;
  const Trace t = trace(s);
  ASSERT_EQ(t.flip_frames.size(), 31u);  // the first level + 30 flips
  EXPECT_EQ(t.flip_frames[0], 0);
  EXPECT_EQ(t.flip_frames[1], s.lead_in_frames);
  std::set<int> holds;
  for (std::size_t i = 2; i < t.flip_frames.size(); ++i) {
    const int hold = t.flip_frames[i] - t.flip_frames[i - 1];
    EXPECT_GE(hold, s.hold_frames_min);
    EXPECT_LE(hold, s.hold_frames_max);
    holds.insert(hold);
    EXPECT_NE(t.levels[i], t.levels[i - 1]);
  }
  EXPECT_EQ(holds.size(), 3u);  // 5, 6 and 7 all drawn in 30 flips
  EXPECT_EQ(t.levels[0], Level::dark);
  EXPECT_EQ(t.delays[0], 0.0);
  double lo = 1.0, hi = 0.0;
  for (std::size_t i = 1; i < t.delays.size(); ++i) {
    EXPECT_GE(t.delays[i], 0.0);
    EXPECT_LT(t.delays[i], s.publish_dither_s);
    lo = std::min(lo, t.delays[i]);
    hi = std::max(hi, t.delays[i]);
  }
  EXPECT_GT(hi - lo, 0.5 * s.publish_dither_s);  // spread over the range
  // The last flip is held before the end.
  EXPECT_GE(t.frames - t.flip_frames.back(), s.hold_frames_min);
  const Trace again = trace(s);
  EXPECT_EQ(again.flip_frames, t.flip_frames);
  EXPECT_EQ(again.delays, t.delays);
}

TEST(FlipSequencer, RenderLevelRegion) {
  LatencySettings s;
  s.projector_region_px = {10, 20, 30, 40};
  s.dark_value = 5;
  const cv::Mat bright = render_level(Level::bright, cv::Size(100, 80), s);
  EXPECT_EQ(bright.at<std::uint8_t>(25, 15), 255);
  EXPECT_EQ(bright.at<std::uint8_t>(5, 5), 5);
  EXPECT_EQ(cv::countNonZero(bright == 255), 30 * 40);
  const cv::Mat dark = render_level(Level::dark, cv::Size(100, 80), s);
  EXPECT_EQ(cv::countNonZero(dark != 5), 0);
}

TEST(FlipSequencer, MeanGreyOfRegion) {
  cv::Mat bgr(50, 60, CV_8UC3, cv::Scalar(30, 60, 90));
  EXPECT_DOUBLE_EQ(mean_grey(bgr, {0, 0, 0, 0}), 60.0);
  cv::Mat mono(50, 60, CV_8UC1, cv::Scalar(0));
  mono(cv::Rect(10, 10, 10, 10)).setTo(200);
  EXPECT_DOUBLE_EQ(mean_grey(mono, {10, 10, 10, 10}), 200.0);
  EXPECT_TRUE(std::isnan(mean_grey(mono, {100, 100, 10, 10})));  // outside the frame
}

}  // namespace
}  // namespace mpar::latency_calibration
