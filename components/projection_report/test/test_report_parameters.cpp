// SPDX-License-Identifier: Apache-2.0
// ReportSettings' parameter table: the README shows it, the defaults obey it, rule breakers are
// refused, and a bin width changes the grouping.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/projection_report/report.hpp"
#include "report_test_data.hpp"

namespace mpar::projection_report {
namespace {

TEST(ReportParameters, ReadmeTableIsTheTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_report",
                                                        params::markdown_table(report_parameters())));
}

TEST(ReportParameters, DefaultsObeyTheTable) {
  EXPECT_TRUE(params::violations(report_parameters(), ReportSettings{}).empty());
  EXPECT_NO_THROW(ReportSettings{}.validate());
  std::set<std::string> names;
  for (const auto& f : report_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
}

TEST(ReportParameters, RuleBreakersAreRefused) {
  ReportSettings s;
  s.distance_bin_m = 0.0;
  try {
    s.validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "projection report settings: invalid settings:\n  distance_bin_m = 0.0: must be (0, 10] m");
  }
  s = ReportSettings{};
  s.angle_bin_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = ReportSettings{};
  s.figure_width_px = 100;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = ReportSettings{};
  s.scatter_max_points = 0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = ReportSettings{};
  s.ellipse_sigma = -2.0;
  EXPECT_THROW(build_report({}, s), std::invalid_argument);  // the report validates before it groups
}

TEST(ReportParameters, BinWidthChangesTheGroups) {
  std::vector<testing::Mark> marks;
  for (const double d : {0.96, 1.04, 1.26}) {
    testing::Mark m;
    m.distance_m = d;
    m.error_x_mm = d;
    marks.push_back(m);
  }
  const auto rows = parse_check_csv(testing::csv(marks), "bins.csv");
  ReportSettings s;
  std::set<std::string> tenth, fifth;
  for (const auto& g : build_report(rows, s).groups) {
    if (g.dimension == Dimension::distance) tenth.insert(g.group);
  }
  EXPECT_EQ(tenth, (std::set<std::string>{"1.0 m", "1.3 m"}));
  s.distance_bin_m = 0.05;
  for (const auto& g : build_report(rows, s).groups) {
    if (g.dimension == Dimension::distance) fifth.insert(g.group);
  }
  EXPECT_EQ(fifth, (std::set<std::string>{"0.95 m", "1.05 m", "1.25 m"}));
  EXPECT_EQ(bin_index(-0.04, 0.1), 0);
  // A row without a pose (empty distance): in the totals, in no distance bin.
  std::string text = testing::csv(marks);
  text += testing::line(marks[0]) + "\n";
  const std::size_t at = text.rfind("homography,") + 11;
  text.replace(at, text.find(',', at) - at, "");
  const Report with_gap = build_report(parse_check_csv(text, "gap.csv"), ReportSettings{});
  EXPECT_EQ(with_gap.rows_without_pose, 1u);
  EXPECT_EQ(with_gap.find("true", Dimension::all, "all")->x.n, 4u);
  EXPECT_EQ(with_gap.find("true", Dimension::distance, "1.0 m")->x.n, 2u);
  EXPECT_EQ(bin_label(Dimension::angle, -3, 10.0), "-30 deg");
  EXPECT_EQ(bin_label(Dimension::distance, 4, 0.25), "1.00 m");
}

}  // namespace
}  // namespace mpar::projection_report
