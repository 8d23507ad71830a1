// SPDX-License-Identifier: Apache-2.0
// The strict check CSV reader: quoted fields, missing marks, and every refusal with its rule and line.
#include <gtest/gtest.h>

#include <cmath>

#include "mpar/projection_report/check_csv.hpp"
#include "report_test_data.hpp"

namespace mpar::projection_report {
namespace {

using testing::csv;
using testing::kHeader;
using testing::Mark;

std::string with_rows(const std::vector<std::string>& lines) {
  std::string out = std::string(kHeader) + "\n";
  for (const auto& l : lines) out += l + "\n";
  return out;
}

/// The rule and line of the refusal of `text`, or a failure when it is accepted.
::testing::AssertionResult refused(const std::string& text, CsvRule rule, std::size_t line) {
  try {
    parse_check_csv(text, "t.csv");
  } catch (const CsvError& e) {
    if (e.rule() == rule && e.line() == line && e.source() == "t.csv") return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "refused as " << rule_name(e.rule()) << " at line " << e.line() << ": "
                                         << e.what();
  }
  return ::testing::AssertionFailure() << "accepted";
}

TEST(CheckCsv, HeaderIsTheDocumentedOne) { EXPECT_STREQ(kCheckCsvHeader, kHeader); }

TEST(CheckCsv, ReadsRowsQuotedFieldsAndMissingMarks) {
  Mark ok;
  ok.error_x_mm = 1.25;
  ok.error_y_mm = -0.5;
  ok.truth_x_mm = 1.0;
  ok.truth_y_mm = -0.25;
  Mark lost;
  lost.mark = 1;
  lost.outcome = "quality_gate";
  lost.reason = "occluded, roundness 0.64 of the \"median\" dot";
  Mark multi = lost;
  multi.mark = 2;
  multi.outcome = "insufficient_data";
  multi.reason = "not found\nsecond line";
  Mark after = ok;
  after.mark = 3;
  after.truth_x_mm.reset();
  after.truth_y_mm.reset();
  const auto rows = parse_check_csv(csv({ok, lost, multi, after}), "a.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].run, "true");
  EXPECT_EQ(rows[0].outcome.code, Code::ok);
  EXPECT_DOUBLE_EQ(*rows[0].error_x_mm, 1.25);
  EXPECT_DOUBLE_EQ(*rows[0].error_y_mm, -0.5);
  EXPECT_NEAR(*rows[0].error_mm, std::hypot(1.25, 0.5), 1e-8);
  EXPECT_NEAR(*rows[0].measured_x_m, -0.4 + 0.00125, 1e-9);
  EXPECT_TRUE(rows[0].has_truth());
  EXPECT_DOUBLE_EQ(*rows[0].truth_error_y_mm, -0.25);
  EXPECT_EQ(rows[1].outcome.code, Code::quality_gate);
  EXPECT_EQ(rows[1].outcome.detail, "occluded, roundness 0.64 of the \"median\" dot");
  EXPECT_FALSE(rows[1].usable());
  EXPECT_FALSE(rows[1].error_mm.has_value());
  EXPECT_EQ(rows[2].outcome.detail, "not found\nsecond line");
  EXPECT_EQ(rows[2].line, 4u);
  EXPECT_EQ(rows[3].line, 6u);  // the quoted newline is a line of the file
  EXPECT_FALSE(rows[3].has_truth());
  EXPECT_EQ(rows[3].source, "a.csv");
  EXPECT_EQ(rows[3].correction_state, "off");
  EXPECT_EQ(rows[0].kind, "dot");
  EXPECT_EQ(rows[0].mapping, "homography");
}

TEST(CheckCsv, CrLfAndAMissingLastLineEndAreAccepted) {
  const std::string a = std::string(kHeader) + "\r\n" + testing::line(Mark{}) + "\r\n" + testing::line(Mark{});
  const auto rows = parse_check_csv(a, "crlf.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].corrections_applied, 0);
  EXPECT_EQ(rows[1].line, 3u);
  EXPECT_TRUE(parse_check_csv(std::string(kHeader) + "\n", "empty.csv").empty());
}

TEST(CheckCsv, BadHeaderIsRefusedNamingTheColumn) {
  std::string h = kHeader;
  h.replace(h.find("angle_deg"), 9, "angle");
  try {
    parse_check_csv(h + "\n", "h.csv");
    FAIL() << "accepted";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.rule(), CsvRule::bad_header);
    EXPECT_EQ(e.line(), 1u);
    EXPECT_STREQ(
        e.what(),
        "h.csv:1: bad_header: the first line must be exactly the check CSV header (23 columns: run,check,...); "
        "column 7 is \"angle\", expected \"angle_deg\"");
  }
  EXPECT_TRUE(refused(std::string(kHeader) + ",extra\n", CsvRule::bad_header, 1));
  EXPECT_TRUE(refused(std::string(kHeader).substr(0, std::string(kHeader).rfind(',')) + "\n", CsvRule::bad_header, 1));
  EXPECT_TRUE(refused(" " + std::string(kHeader) + "\n", CsvRule::bad_header, 1));
  EXPECT_TRUE(refused("", CsvRule::no_header, 1));
}

TEST(CheckCsv, WrongColumnCountIsRefusedWithItsLine) {
  const std::string good = testing::line(Mark{});
  EXPECT_TRUE(refused(with_rows({good, good.substr(0, good.rfind(','))}), CsvRule::column_count, 3));
  EXPECT_TRUE(refused(with_rows({good + ",1"}), CsvRule::column_count, 2));
  try {
    parse_check_csv(with_rows({good, good + ",1"}), "c.csv");
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_STREQ(e.what(), "c.csv:3: column_count: 24 fields, the header has 23");
  }
}

TEST(CheckCsv, NonNumbersAreRefusedNamingTheColumn) {
  Mark m;
  std::string l = testing::line(m);
  const auto replace_field = [](std::string row, int index, const std::string& value) {
    std::size_t start = 0;
    for (int i = 0; i < index; ++i) start = row.find(',', start) + 1;
    const std::size_t end = row.find(',', start);
    return row.replace(start, end - start, value);
  };
  try {
    parse_check_csv(with_rows({replace_field(l, 5, "1.0m")}), "n.csv");
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_EQ(e.rule(), CsvRule::not_a_number);
    EXPECT_STREQ(e.what(), "n.csv:2: not_a_number: distance_m = \"1.0m\" is not a finite number");
  }
  EXPECT_TRUE(refused(with_rows({l, replace_field(l, 15, "nan")}), CsvRule::not_a_number, 3));
  EXPECT_TRUE(refused(with_rows({replace_field(l, 6, "inf")}), CsvRule::not_a_number, 2));
  EXPECT_TRUE(refused(with_rows({replace_field(l, 1, "-1")}), CsvRule::not_a_number, 2));   // check index
  EXPECT_TRUE(refused(with_rows({replace_field(l, 7, "2.5")}), CsvRule::not_a_number, 2));  // mark index
  EXPECT_TRUE(refused(with_rows({replace_field(l, 2, " 5")}), CsvRule::not_a_number, 2));   // stamp_ns
  EXPECT_TRUE(refused(with_rows({replace_field(l, 9, "")}), CsvRule::empty_required, 2));   // planned_x_m
  EXPECT_TRUE(refused(with_rows({replace_field(l, 11, "")}), CsvRule::empty_required, 2));  // outcome
  // No tracked pose: distance and angle may be empty (the row is in no distance/angle bin).
  const auto no_pose = parse_check_csv(with_rows({replace_field(replace_field(l, 5, ""), 6, "")}), "p.csv");
  ASSERT_EQ(no_pose.size(), 1u);
  EXPECT_FALSE(no_pose[0].distance_m.has_value());
  EXPECT_FALSE(no_pose[0].angle_deg.has_value());
  EXPECT_TRUE(refused(with_rows({replace_field(l, 0, "")}), CsvRule::empty_required, 2));
  EXPECT_TRUE(refused(with_rows({replace_field(l, 11, "fine")}), CsvRule::unknown_value, 2));
  EXPECT_TRUE(refused(with_rows({replace_field(l, 8, "cross")}), CsvRule::unknown_value, 2));
  EXPECT_TRUE(refused(with_rows({replace_field(l, 4, "depth")}), CsvRule::unknown_value, 2));
  EXPECT_TRUE(refused(with_rows({replace_field(l, 21, "on")}), CsvRule::unknown_value, 2));
}

TEST(CheckCsv, MissingMarksMustNotCarryAnErrorAndUsableOnesMust) {
  Mark lost;
  lost.outcome = "insufficient_data";
  lost.reason = "not found";
  std::string l = testing::line(lost);
  // A zero error written for a missing mark would be averaged in: refused.
  std::string zero = l;
  zero.replace(zero.find(",,,,,"), 5, ",0,0,0,0,0");
  EXPECT_TRUE(refused(with_rows({zero}), CsvRule::inconsistent, 2));
  Mark ok;
  std::string no_error = testing::line(ok);
  std::size_t start = 0;
  for (int i = 0; i < 17; ++i) start = no_error.find(',', start) + 1;
  no_error.replace(start, no_error.find(',', start) - start, "");  // error_mm empty
  EXPECT_TRUE(refused(with_rows({no_error}), CsvRule::inconsistent, 2));
  Mark half = ok;
  half.truth_x_mm = 1.0;
  half.truth_y_mm = 1.0;
  std::string t = testing::line(half);
  start = 0;
  for (int i = 0; i < 20; ++i) start = t.find(',', start) + 1;
  t.replace(start, t.find(',', start) - start, "");  // truth_error_mm empty, the others present
  EXPECT_TRUE(refused(with_rows({t}), CsvRule::inconsistent, 2));
  Mark reasoned = ok;
  reasoned.reason = "why";
  EXPECT_TRUE(refused(with_rows({testing::line(reasoned)}), CsvRule::inconsistent, 2));
}

TEST(CheckCsv, QuotesAndBlankLinesAreStrict) {
  Mark lost;
  lost.outcome = "quality_gate";
  lost.reason = "a, b";
  std::string l = testing::line(lost);
  std::string open = l;
  open.erase(open.find("b\"") + 1, 1);  // the closing quote removed: runs to the end
  EXPECT_TRUE(refused(with_rows({testing::line(Mark{}), open}), CsvRule::unterminated_quote, 3));
  std::string after = l;
  after.insert(after.find("b\"") + 2, "x");  // text after the closing quote
  EXPECT_TRUE(refused(with_rows({after}), CsvRule::bad_quote, 2));
  Mark inner = lost;
  inner.reason = "say";
  std::string mid = testing::line(inner);
  mid.insert(mid.find("say") + 1, "\"");  // a quote inside an unquoted field
  EXPECT_TRUE(refused(with_rows({mid}), CsvRule::bad_quote, 2));
  EXPECT_TRUE(refused(with_rows({testing::line(Mark{}), "", testing::line(Mark{})}), CsvRule::empty_line, 3));
}

TEST(CheckCsv, FilesAreReadInOrderAndAMissingFileIsNamed) {
  Mark a;
  a.run = "given";
  Mark b;
  b.run = "given+correction";
  const std::string fa = testing::write_temp("a.csv", csv({a, a}));
  const std::string fb = testing::write_temp("b.csv", csv({b}));
  const auto rows = read_check_csvs({fa, fb});
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].run, "given+correction");
  EXPECT_EQ(rows[2].source, fb);
  EXPECT_EQ(rows[1].line, 3u);
  try {
    read_check_csv(fa + ".absent");
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_EQ(e.rule(), CsvRule::cannot_open);
    EXPECT_EQ(e.source(), fa + ".absent");
  }
}

TEST(CheckCsv, QuoteRoundTrip) {
  EXPECT_EQ(csv_quote("plain"), "plain");
  EXPECT_EQ(csv_quote("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_quote("say \"x\""), "\"say \"\"x\"\"\"");
}

}  // namespace
}  // namespace mpar::projection_report
