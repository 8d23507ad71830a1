// SPDX-License-Identifier: Apache-2.0
// The check record's CSV (the report's input) and summaries: exact columns, empty cells for what
// was not measured (never a zero error), quoting, and statistics over the measured marks only.
#include <gtest/gtest.h>

#include <sstream>

#include <mpar/projection_check/check_record.hpp>

namespace mpar::projection_check {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

CheckRecord two_marks() {
  CheckRecord r;
  r.run = "given+correction";
  r.check = 7;
  r.stamp_ns = 1'200'000'000;
  MarkRecord a;
  a.surface = "wall";
  a.mark = 3;
  a.planned_m = {0.14, 0.155};
  a.measured_m = {0.1412, 0.1545};
  a.error_x_mm = 1.2;
  a.error_y_mm = -0.5;
  a.error_mm = std::hypot(1.2, 0.5);
  a.truth_error_mm = Eigen::Vector2d(1.0, -0.4);
  a.distance_m = 1.1;
  a.angle_deg = -20.0;
  MarkRecord b = a;
  b.kind = MarkKind::tag_corner;
  b.mark = 2;
  b.outcome = Outcome::failure(Code::quality_gate, "occluded, \"half\" hidden");
  b.truth_error_mm.reset();
  r.marks = {a, b};
  r.correction_state = "verifying";
  r.corrections_applied = 1;
  return r;
}

TEST(CheckRecord, HeaderIsTheReportsContract) {
  EXPECT_EQ(csv_header(),
            "run,check,stamp_ns,surface,mapping,distance_m,angle_deg,mark,kind,planned_x_m,planned_y_m,outcome,reason,"
            "measured_x_m,measured_y_m,error_x_mm,error_y_mm,error_mm,truth_error_x_mm,truth_error_y_mm,truth_error_mm,"
            "correction_state,corrections_applied\n");
}

TEST(CheckRecord, RowsHaveEveryColumnAndLeaveUnmeasuredCellsEmpty) {
  std::istringstream in(csv_rows(two_marks()));
  std::string line;
  const std::size_t columns = split_csv_line(csv_header().substr(0, csv_header().size() - 1)).size();
  ASSERT_TRUE(std::getline(in, line));
  auto a = split_csv_line(line);
  ASSERT_EQ(a.size(), columns);
  EXPECT_EQ(a[0], "given+correction");
  EXPECT_EQ(a[1], "7");
  EXPECT_EQ(a[2], "1200000000");
  EXPECT_EQ(a[4], "homography");
  EXPECT_DOUBLE_EQ(std::stod(a[5]), 1.1);
  EXPECT_DOUBLE_EQ(std::stod(a[6]), -20.0);
  EXPECT_EQ(a[8], "dot");
  EXPECT_EQ(a[11], "ok");
  EXPECT_EQ(a[12], "");
  EXPECT_DOUBLE_EQ(std::stod(a[15]), 1.2);
  EXPECT_DOUBLE_EQ(std::stod(a[16]), -0.5);
  EXPECT_DOUBLE_EQ(std::stod(a[18]), 1.0);
  EXPECT_EQ(a[21], "verifying");
  EXPECT_EQ(a[22], "1");
  ASSERT_TRUE(std::getline(in, line));
  auto b = split_csv_line(line);
  ASSERT_EQ(b.size(), columns);
  EXPECT_EQ(b[8], "tag_corner");
  EXPECT_EQ(b[11], "quality_gate");
  EXPECT_EQ(b[12], "occluded, \"half\" hidden");  // quoted on the way out, read back whole
  for (int c = 13; c <= 20; ++c) EXPECT_EQ(b[static_cast<std::size_t>(c)], "") << "column " << c;
  EXPECT_FALSE(std::getline(in, line));
}

TEST(CheckRecord, SummaryCountsOnlyMeasuredMarks) {
  const CheckRecord r = two_marks();
  const ErrorSummary s = summarise(r);
  EXPECT_EQ(s.planned, 2);
  EXPECT_EQ(s.usable, 1);
  EXPECT_NEAR(s.median_mm, std::hypot(1.2, 0.5), 1e-12);
  // |(1.2, -0.5) - (1.0, -0.4)| over the one mark with both.
  EXPECT_NEAR(median_measurement_error_mm(r), std::hypot(0.2, 0.1), 1e-12);
  CheckRecord none = r;
  none.marks.pop_back();
  none.marks.front().truth_error_mm.reset();
  EXPECT_TRUE(std::isnan(median_measurement_error_mm(none)));
}

TEST(CheckRecord, CellsAreQuotedOnlyWhenNeeded) {
  EXPECT_EQ(csv_cell("wall"), "wall");
  EXPECT_EQ(csv_cell("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_cell("say \"x\""), "\"say \"\"x\"\"\"");
  EXPECT_EQ(csv_cell("two\nlines"), "\"two\nlines\"");
}

}  // namespace
}  // namespace mpar::projection_check
