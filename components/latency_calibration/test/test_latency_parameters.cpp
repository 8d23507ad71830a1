// SPDX-License-Identifier: Apache-2.0
// LatencySettings' table: the README shows it, the defaults pass it, cross-field rules refuse.
#include <gtest/gtest.h>

#include <set>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/latency_calibration/latency_calibration.hpp"

namespace mpar::latency_calibration {
namespace {

TEST(LatencyParameters, ReadmeTableIsTheTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "latency_calibration",
                                                        params::markdown_table(latency_parameters())));
}

TEST(LatencyParameters, DefaultsHoldAndNamesAreUnique) {
  EXPECT_NO_THROW(LatencySettings{}.validate());
  std::set<std::string> names;
  for (const auto& f : latency_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
}

TEST(LatencyParameters, CrossFieldRulesRefuse) {
  LatencySettings s;
  s.hold_frames_min = 9;
  s.hold_frames_max = 6;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = LatencySettings{};
  s.dark_value = 200;
  s.bright_value = 100;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = LatencySettings{};
  s.camera_region_px = {1, 2, 3};
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = LatencySettings{};
  s.camera_exposure_s = -0.01;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::latency_calibration
