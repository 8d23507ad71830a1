// SPDX-License-Identifier: Apache-2.0
// DetectorSettings' parameter table: the README shows it, live settings change a running detector,
// the others are refused.
#include <gtest/gtest.h>

#include <mpar/testing/readme_parameters.hpp>
#include <mpar/testing/synthetic_tag.hpp>

#include "mpar/apriltag_detector/detector.hpp"

namespace mpar::apriltag {
namespace {

TEST(DetectorParameters, ReadmeTableIsTheTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "apriltag_detector",
                                                        params::markdown_table(detector_parameters())));
}

TEST(DetectorParameters, EveryTableRuleHoldsForTheDefaults) {
  EXPECT_TRUE(params::violations(detector_parameters(), DetectorSettings{}).empty());
  // Each field appears once.
  std::set<std::string> names;
  for (const auto& f : detector_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
}

TEST(DetectorParameters, LiveThresholdTakesEffectOnTheNextFrame) {
  DetectorSettings s;
  s.adaptive_decimation = false;
  Detector detector(s);
  testing::SyntheticTag tag;
  tag.family = "tag36h11";
  tag.id = 5;
  tag.H_px_cells = testing::homography_for_corners(
      "tag36h11", {cv::Point2d(250, 310), cv::Point2d(390, 310), cv::Point2d(390, 170), cv::Point2d(250, 170)});
  const cv::Mat image = testing::render_tags({640, 480}, {tag});
  ASSERT_EQ(detector.detect(image, "mono8").detections.size(), 1u);
  // A rendered tag decodes with a margin far below 1e6: the raised threshold drops it.
  s.min_decision_margin = 1e6;
  detector.update_live_settings(s);
  EXPECT_EQ(detector.detect(image, "mono8").detections.size(), 0u);
  s.min_decision_margin = 0.0;
  detector.update_live_settings(s);
  EXPECT_EQ(detector.detect(image, "mono8").detections.size(), 1u);
}

TEST(DetectorParameters, SettingsThatNeedANewDetectorAreRefused) {
  DetectorSettings s;
  Detector detector(s);
  DetectorSettings other = s;
  other.family = "tag25h9";
  other.max_hamming = 1;
  try {
    detector.update_live_settings(other);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "apriltag detector: family, max_hamming can only be set at construction");
  }
  EXPECT_EQ(detector.settings().family, "tag36h11");
  other = s;
  other.min_decision_margin = -1.0;  // invalid: refused, detector unchanged
  EXPECT_THROW(detector.update_live_settings(other), std::invalid_argument);
  EXPECT_EQ(detector.settings().min_decision_margin, 0.0);
}

}  // namespace
}  // namespace mpar::apriltag
