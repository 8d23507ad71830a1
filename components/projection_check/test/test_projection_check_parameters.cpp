// SPDX-License-Identifier: Apache-2.0
// The parameter tables of the projection_check core: the README shows them, the defaults obey them,
// and settings that break a rule are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/projection_check/check_sequencer.hpp"
#include "mpar/projection_check/check_settings.hpp"
#include "mpar/projection_check/mark_detection.hpp"
#include "mpar/projection_check/marks.hpp"
#include "mpar/projection_check/projected_tag.hpp"
#include "mpar/projection_check/world_mapping.hpp"

namespace mpar::projection_check {
namespace {

TEST(ProjectionCheckParameters, ReadmeTablesAreTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_check_marks",
                                                        params::markdown_table(mark_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_check_detection",
                                                        params::markdown_table(detection_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_check_world_mapping",
                                                        params::markdown_table(world_mapping_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_check_node",
                                                        params::markdown_table(check_node_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_check_schedule",
                                                        params::markdown_table(check_schedule_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_check_projected_tag",
                                                        params::markdown_table(projected_tag_parameters())));
}

template <class S>
void expect_defaults_obey(const params::Table<S>& table) {
  EXPECT_TRUE(params::violations(table, S{}).empty());
  std::set<std::string> names;
  for (const auto& f : table) EXPECT_TRUE(names.insert(f.name).second) << f.name;
}

TEST(ProjectionCheckParameters, DefaultsObeyTheTables) {
  expect_defaults_obey(mark_parameters());
  expect_defaults_obey(detection_parameters());
  expect_defaults_obey(world_mapping_parameters());
  expect_defaults_obey(check_node_parameters());
  expect_defaults_obey(check_schedule_parameters());
  expect_defaults_obey(projected_tag_parameters());
  EXPECT_NO_THROW(MarkSettings{}.validate());
  EXPECT_NO_THROW(DetectionSettings{}.validate());
  EXPECT_NO_THROW(WorldMappingSettings{}.validate());
}

TEST(ProjectionCheckParameters, RuleBreakingSettingsAreRefused) {
  MarkSettings m;
  m.rows = 1;
  EXPECT_THROW(MarkLayout{m}, std::invalid_argument);
  m = MarkSettings{};
  m.mark_radius_mm = 40.0;  // dots closer than 4 radii
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m = MarkSettings{};
  m.width_m = std::nan("");
  EXPECT_THROW(m.validate(), std::invalid_argument);

  DetectionSettings d;
  d.centroid_radius_px = 0.0;
  EXPECT_THROW(d.validate(), std::invalid_argument);
  d = DetectionSettings{};
  d.min_contrast = -1.0;
  EXPECT_THROW(d.validate(), std::invalid_argument);
  d = DetectionSettings{};
  d.weight_cap = d.weight_threshold;  // no graded weight left
  EXPECT_THROW(d.validate(), std::invalid_argument);

  WorldMappingSettings w;
  w.min_corners = 3;
  EXPECT_THROW(w.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::projection_check
