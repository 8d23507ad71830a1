// SPDX-License-Identifier: Apache-2.0
// The parameter tables of the calibration core: the README shows them, the defaults obey them, and
// settings that break a rule are refused.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/calibration/gray_code.hpp"
#include "mpar/calibration/local_homography.hpp"

namespace mpar::calibration {
namespace {

TEST(CalibrationParameters, ReadmeTablesAreTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "gray_code",
                                                        params::markdown_table(gray_code_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "local_homography",
                                                        params::markdown_table(local_homography_parameters())));
}

template <class S>
void expect_defaults_obey(const params::Table<S>& table) {
  EXPECT_TRUE(params::violations(table, S{}).empty());
  std::set<std::string> names;
  for (const auto& f : table) EXPECT_TRUE(names.insert(f.name).second) << f.name;
}

TEST(CalibrationParameters, DefaultsObeyTheTables) {
  expect_defaults_obey(gray_code_parameters());
  expect_defaults_obey(local_homography_parameters());
  EXPECT_NO_THROW(GrayCodeSettings{}.validate());
  EXPECT_NO_THROW(LocalHomographySettings{}.validate());
}

TEST(CalibrationParameters, RuleBreakingSettingsAreRefused) {
  GrayCodeSettings g;
  g.width_px = 1;
  EXPECT_THROW(g.validate(), std::invalid_argument);
  g = GrayCodeSettings{};
  g.min_contrast = 0.0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
  g = GrayCodeSettings{};
  g.min_direct_range = std::nan("");
  EXPECT_THROW(g.validate(), std::invalid_argument);
  g = GrayCodeSettings{};
  g.min_contrast = g.min_direct_range + 1.0;
  EXPECT_THROW(g.validate(), std::invalid_argument);

  LocalHomographySettings h;
  h.window_px = 32;
  EXPECT_THROW(h.validate(), std::invalid_argument);
  h = LocalHomographySettings{};
  h.window_px = 3;
  EXPECT_THROW(h.validate(), std::invalid_argument);
  h = LocalHomographySettings{};
  h.min_valid_fraction = 0.0;
  EXPECT_THROW(h.validate(), std::invalid_argument);
  h = LocalHomographySettings{};
  h.outlier_threshold_px = -1.0;
  EXPECT_THROW(h.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::calibration
