// SPDX-License-Identifier: Apache-2.0
// PredictorSettings' parameter table: the README shows it, the defaults keep every rule, and bad
// settings are refused naming each rule broken.
#include <gtest/gtest.h>

#include <mpar/testing/readme_parameters.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "mpar/pose_prediction/pose_predictor.hpp"

namespace mpar::pose_prediction {
namespace {

TEST(PredictorParameters, ReadmeTableIsTheTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "pose_prediction",
                                                        params::markdown_table(predictor_parameters())));
}

TEST(PredictorParameters, EveryTableRuleHoldsForTheDefaults) {
  EXPECT_TRUE(params::violations(predictor_parameters(), PredictorSettings{}).empty());
  EXPECT_NO_THROW(PredictorSettings{}.validate());
  std::set<std::string> names;
  for (const auto& f : predictor_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
}

TEST(PredictorParameters, BadSettingsAreRefusedNamingEachRule) {
  PredictorSettings s;
  s.max_horizon_s = -0.1;
  s.jump_threshold_m = 0.0;
  s.buffer_length = 1;
  try {
    PosePredictor p(s);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("max_horizon_s"), std::string::npos) << what;
    EXPECT_NE(what.find("jump_threshold_m"), std::string::npos) << what;
    EXPECT_NE(what.find("buffer_length"), std::string::npos) << what;
  }
  PredictorSettings cross;
  cross.max_horizon_s = 1.0;  // beyond max_vision_age_s 0.5: the cross-field rule
  EXPECT_THROW(cross.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::pose_prediction
