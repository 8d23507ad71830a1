// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "mpar/apriltag_detector/adaptive_decimation.hpp"
#include "mpar/apriltag_detector/detector.hpp"

namespace mpar::apriltag {

TEST(AdaptiveDecimation, EffectiveStepsAreWholeOrOneAndAHalf) {
  EXPECT_EQ(effective_decimations(1.0, 3.0), (std::vector<double>{1.0, 1.5, 2.0, 3.0}));
  EXPECT_EQ(effective_decimations(1.0, 1.0), (std::vector<double>{1.0}));
  EXPECT_EQ(effective_decimations(1.5, 4.0), (std::vector<double>{1.5, 2.0, 3.0, 4.0}));
  EXPECT_EQ(effective_decimations(2.0, 2.5), (std::vector<double>{2.0}));
}

TEST(AdaptiveDecimation, SmallestRecentTagSetsTheStep) {
  AdaptiveDecimationSettings s;  // 1..2, 24 px, window 10, full search every 10
  s.max_decimate = 3.0;
  DecimationChooser chooser(s);
  EXPECT_EQ(chooser.next(), 1.0);  // nothing seen yet
  chooser.observe({80.0, 75.0});   // 75 / 24 = 3.1
  EXPECT_EQ(chooser.next(), 3.0);
  chooser.observe({80.0, 40.0});  // 40 / 24 = 1.67 -> 1.5
  EXPECT_EQ(chooser.next(), 1.5);
  // The 40 px tag stays in the window: the big tags alone do not raise the step again.
  for (int i = 0; i < 7; ++i) {
    chooser.observe({80.0, 75.0});
    EXPECT_EQ(chooser.next(), 1.5) << i;
  }
  chooser.observe({80.0, 75.0});  // 10th frame observed: full search
  EXPECT_EQ(chooser.next(), 1.0);
  chooser.observe({80.0, 75.0});  // 11 frames seen: the window still holds the 40 px one
  EXPECT_EQ(chooser.next(), 1.5);
  chooser.observe({80.0, 75.0});  // now it has left
  EXPECT_EQ(chooser.next(), 3.0);
}

TEST(AdaptiveDecimation, LosingTagsOrFindingNoneSearchesAtTheLowerBound) {
  AdaptiveDecimationSettings s;
  s.full_search_every_frames = 0;
  DecimationChooser chooser(s);
  chooser.observe({60.0, 60.0, 60.0});
  EXPECT_EQ(chooser.next(), 2.0);
  chooser.observe({60.0, 60.0});  // one fewer: maybe a tag too small for the coarse search
  EXPECT_EQ(chooser.next(), 1.0);
  chooser.observe({60.0, 60.0});
  EXPECT_EQ(chooser.next(), 2.0);
  chooser.observe({});
  EXPECT_EQ(chooser.next(), 1.0);
}

TEST(AdaptiveDecimation, SettingsAreValidated) {
  DetectorSettings s;
  s.adaptive_decimation = true;
  s.quad_decimate = 2.5;
  s.quad_decimate_max = 1.5;
  s.adaptive_min_tag_edge_px = 0.0;
  s.adaptive_window_frames = 0;
  s.adaptive_full_search_every = -1;
  s.min_white_black_diff = 300;
  try {
    s.validate("node '/apriltag_detector'");
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const char* key :
         {"node '/apriltag_detector'", "quad_decimate = 2.5: must be 1.5 or a whole number", "quad_decimate_max",
          "adaptive_min_tag_edge_px", "adaptive_window_frames", "adaptive_full_search_every", "min_white_black_diff"}) {
      EXPECT_NE(msg.find(key), std::string::npos) << key << " missing in: " << msg;
    }
  }
  s = DetectorSettings{};
  s.adaptive_decimation = false;
  s.quad_decimate_max = 0.0;  // unused without adaptive decimation
  EXPECT_NO_THROW(s.validate());
}

}  // namespace mpar::apriltag
