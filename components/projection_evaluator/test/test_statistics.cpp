// SPDX-License-Identifier: Apache-2.0
// Median / p95 / max of known sets and the table rows they make.
#include <gtest/gtest.h>

#include <cmath>

#include <mpar/projection_evaluator/statistics.hpp>

using namespace mpar::projection_evaluator;

TEST(Statistics, OddSetInterpolatesBetweenRanks) {
  // Sorted {1, 2, 3}: median at rank 1 = 2; p95 at rank 0.95 * 2 = 1.9 -> 2 + 0.9 (3 - 2).
  const ErrorStats s = error_stats({3.0, 1.0, 2.0});
  EXPECT_EQ(s.points, 3u);
  EXPECT_DOUBLE_EQ(s.median_m, 2.0);
  EXPECT_DOUBLE_EQ(s.p95_m, 2.9);
  EXPECT_DOUBLE_EQ(s.max_m, 3.0);
}

TEST(Statistics, EvenSetMedianIsTheMeanOfTheMiddleTwo) {
  // Sorted {1, 2, 3, 4}: median at rank 1.5 = 2.5; p95 at rank 2.85 -> 3 + 0.85 (4 - 3).
  const ErrorStats s = error_stats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.points, 4u);
  EXPECT_DOUBLE_EQ(s.median_m, 2.5);
  EXPECT_DOUBLE_EQ(s.p95_m, 3.85);
  EXPECT_DOUBLE_EQ(s.max_m, 4.0);
}

TEST(Statistics, HundredValues) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i * 1e-3);
  // Rank 49.5 -> 50.5 mm; rank 94.05 -> 95 + 0.05 mm.
  EXPECT_NEAR(percentile(v, 0.5), 50.5e-3, 1e-15);
  EXPECT_NEAR(percentile(v, 0.95), 95.05e-3, 1e-15);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 0.1);
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1e-3);
}

TEST(Statistics, SingleValueAndEmptySet) {
  const ErrorStats one = error_stats({7.0});
  EXPECT_EQ(one.points, 1u);
  EXPECT_DOUBLE_EQ(one.median_m, 7.0);
  EXPECT_DOUBLE_EQ(one.p95_m, 7.0);
  EXPECT_DOUBLE_EQ(one.max_m, 7.0);
  const ErrorStats none = error_stats({});
  EXPECT_EQ(none.points, 0u);
  EXPECT_TRUE(std::isnan(none.median_m));
  EXPECT_TRUE(std::isnan(none.p95_m));
  EXPECT_TRUE(std::isnan(none.max_m));
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

TEST(ErrorTable, RowsAreInNameOrderWhateverTheArrivalOrder) {
  ErrorTable t;
  t.add("refined", "distance", "90cm", 0.004);
  t.add("homography", "all", "all", 0.010);
  t.add("refined", "all", "all", 0.004);
  t.add("refined", "distance", "100cm", 0.001);
  t.add("refined", "all", "all", 0.001);
  t.add("refined", "all", "all", 0.002);
  const auto rows = t.rows();
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].method + " " + rows[0].by + " " + rows[0].bucket, "homography all all");
  EXPECT_EQ(rows[1].method + " " + rows[1].by + " " + rows[1].bucket, "refined all all");
  // String order: "100cm" before "90cm".
  EXPECT_EQ(rows[2].bucket, "100cm");
  EXPECT_EQ(rows[3].bucket, "90cm");
  EXPECT_EQ(rows[1].stats.points, 3u);
  EXPECT_DOUBLE_EQ(rows[1].stats.median_m, 0.002);
}

TEST(ErrorTable, CsvRowsInMillimetres) {
  ErrorTable t;
  for (double e : {0.004, 0.001, 0.002}) t.add("pose/tracking", "all", "all", e);
  t.add("pose/tracking", "angle", "+0deg", 0.0005);
  // all: median 2 mm, p95 2 + 0.9 * 2 = 3.8 mm, max 4 mm; one point: 0.5 mm throughout.
  EXPECT_EQ(t.csv(),
            "method,by,bucket,points,median_mm,p95_mm,max_mm\n"
            "pose/tracking,all,all,3,2,3.8,4\n"
            "pose/tracking,angle,+0deg,1,0.5,0.5,0.5\n");
}

TEST(ErrorTable, PrintedTable) {
  ErrorTable t;
  for (double e : {0.004, 0.001, 0.002}) t.add("refined", "all", "all", e);
  EXPECT_EQ(t.format(),
            "method       by         bucket       points  median_mm     p95_mm     max_mm\n"
            "refined      all        all               3       2.00       3.80       4.00\n");
  EXPECT_EQ(ErrorTable().format(), "method       by         bucket       points  median_mm     p95_mm     max_mm\n");
}

TEST(ErrorTable, SummaryOfEmptyOrUnknownMethodIsNothing) {
  ErrorTable t;
  EXPECT_FALSE(t.summary("pose/tracking").has_value());
  t.add("pose/tracking", "distance", "90cm", 0.001);  // no total row: no summary either
  EXPECT_FALSE(t.summary("pose/tracking").has_value());
  t.add("pose/tracking", "all", "all", 0.001);
  t.add("pose/tracking", "all", "all", 0.003);
  const auto s = t.summary("pose/tracking");
  ASSERT_TRUE(s.has_value());
  EXPECT_DOUBLE_EQ(s->first, 0.002);
  EXPECT_DOUBLE_EQ(s->second, 0.001 + 0.95 * 0.002);
  EXPECT_FALSE(t.summary("homography/pose/tracking").has_value());
}
