// SPDX-License-Identifier: Apache-2.0
// The parameter tables of the correction core: the README shows them, the defaults obey them, and
// settings that break a rule are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/projection_correction/correction.hpp"

namespace mpar::projection_correction {
namespace {

TEST(CorrectionParameters, ReadmeTableIsTheTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_corrector",
                                                        params::markdown_table(corrector_parameters())));
}

TEST(CorrectionParameters, DefaultsObeyTheTables) {
  EXPECT_TRUE(params::violations(correction_parameters(), CorrectionSettings{}).empty());
  EXPECT_TRUE(params::violations(corrector_parameters(), CorrectorSettings{}).empty());
  std::set<std::string> names;
  for (const auto& f : corrector_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  EXPECT_NO_THROW(CorrectionSettings{}.validate());
  EXPECT_NO_THROW(CorrectorSettings{}.validate());
}

TEST(CorrectionParameters, RuleBreakingSettingsAreRefused) {
  CorrectionSettings s;
  s.loss_scale_mm = 0.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = CorrectionSettings{};
  s.max_rotation_deg = std::nan("");
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = CorrectionSettings{};
  s.min_marks = 2;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = CorrectionSettings{};
  s.min_improvement_fraction = 1.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  // The estimator refuses them too (settings are a programming error, not bad data).
  EXPECT_THROW(estimate_correction({}, ProjectorCalibration{}, s), std::invalid_argument);

  CorrectorSettings c;
  c.max_age_s = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = CorrectorSettings{};
  c.estimator.max_iterations = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_THROW(Corrector(ProjectorCalibration{}, c), std::invalid_argument);
}

TEST(CorrectionParameters, TheFocalAndLossChoicesAreNamed) {
  const auto* focal = params::find(corrector_parameters(), "estimator.focal");
  ASSERT_NE(focal, nullptr);
  CorrectorSettings c;
  focal->set(c, params::Value(std::string("separate")));
  EXPECT_EQ(c.estimator.focal, FocalMode::separate);
  EXPECT_THROW(focal->set(c, params::Value(std::string("both"))), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::projection_correction
