// SPDX-License-Identifier: Apache-2.0
// Box-plot and ellipse statistics against values computed by hand (worked in the comments).
#include <gtest/gtest.h>

#include <cmath>

#include "mpar/projection_report/statistics.hpp"

namespace mpar::projection_report {
namespace {

TEST(Statistics, BoxFiguresMatchHandComputedValues) {
  // 1..9 and 40, shuffled. Type-7 quantiles, h = 9 p: q1 h = 2.25 -> 3 + 0.25 = 3.25; median
  // h = 4.5 -> 5.5; q3 h = 6.75 -> 7.75; p95 h = 8.55 -> 9 + 0.55 * 31 = 26.05. IQR 4.5, fences
  // -3.5 and 14.5: whiskers 1 and 9, 40 an outlier. Mean 8.5; squared deviations sum to 1162.5,
  // std = sqrt(1162.5 / 9) = 11.36515...
  const auto s = axis_statistics({7, 40, 1, 9, 3, 5, 2, 8, 4, 6}, 3);
  EXPECT_EQ(s.n, 10u);
  EXPECT_EQ(s.missing, 3u);
  EXPECT_DOUBLE_EQ(s.q1, 3.25);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.q3, 7.75);
  EXPECT_NEAR(s.p95, 26.05, 1e-12);
  EXPECT_DOUBLE_EQ(s.whisker_low, 1.0);
  EXPECT_DOUBLE_EQ(s.whisker_high, 9.0);
  ASSERT_EQ(s.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(s.outliers[0], 40.0);
  EXPECT_DOUBLE_EQ(s.mean, 8.5);
  EXPECT_NEAR(s.std, std::sqrt(1162.5 / 9.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 40.0);
}

TEST(Statistics, LowOutliersAndWhiskerFactor) {
  // -20, 0, 1, 2, 3: q1 = 0, q3 = 2, IQR 2, fences -3 and 5 -> -20 is an outlier, whiskers 0 and 3.
  const auto s = axis_statistics({3, -20, 1, 0, 2}, 0);
  EXPECT_DOUBLE_EQ(s.median, 1.0);
  EXPECT_DOUBLE_EQ(s.whisker_low, 0.0);
  EXPECT_DOUBLE_EQ(s.whisker_high, 3.0);
  ASSERT_EQ(s.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(s.outliers[0], -20.0);
  // Factor 20: fences -40 and 42, nothing is an outlier, whiskers are the extremes.
  const auto w = axis_statistics({3, -20, 1, 0, 2}, 0, 20.0);
  EXPECT_TRUE(w.outliers.empty());
  EXPECT_DOUBLE_EQ(w.whisker_low, -20.0);
}

TEST(Statistics, OneAndTwoSamplesAndNone) {
  const auto one = axis_statistics({2.5}, 1);
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.median, 2.5);
  EXPECT_DOUBLE_EQ(one.q1, 2.5);
  EXPECT_DOUBLE_EQ(one.p95, 2.5);
  EXPECT_DOUBLE_EQ(one.std, 0.0);
  const auto two = axis_statistics({1.0, 3.0}, 0);
  EXPECT_DOUBLE_EQ(two.median, 2.0);
  EXPECT_DOUBLE_EQ(two.q1, 1.5);
  EXPECT_DOUBLE_EQ(two.p95, 2.9);
  EXPECT_DOUBLE_EQ(two.std, std::sqrt(2.0));
  const auto none = axis_statistics({}, 4);
  EXPECT_FALSE(none.defined());
  EXPECT_EQ(none.missing, 4u);
  EXPECT_THROW(quantile_sorted({}, 0.5), std::invalid_argument);
}

TEST(Statistics, EllipsesMatchHandComputedValues) {
  // (1, 0), (-1, 0), (0, 2), (0, -2): mean 0; var x = 2/3, var y = 8/3, cov 0: the major axis is y.
  const auto a = error_ellipse({1, -1, 0, 0}, {0, 0, 2, -2}, 2.0);
  EXPECT_EQ(a.n, 4u);
  EXPECT_NEAR(a.mean_x, 0.0, 1e-15);
  EXPECT_NEAR(a.std_x, std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(a.std_y, std::sqrt(8.0 / 3.0), 1e-12);
  EXPECT_NEAR(a.aligned_semi_x, 2.0 * std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(a.semi_major, 2.0 * std::sqrt(8.0 / 3.0), 1e-12);
  EXPECT_NEAR(a.semi_minor, 2.0 * std::sqrt(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(a.major_angle_deg, 90.0, 1e-9);
  // (1, 1), (-1, -1), (2, 2), (-2, -2) + (3, 3): all on y = x: minor 0, angle 45.
  // mean (0.6, 0.6); deviations 0.4, -1.6, 1.4, -2.6, 2.4: squares sum 17.2, var 4.3 = cov.
  // Eigenvalues 8.6 and 0.
  const auto b = error_ellipse({1, -1, 2, -2, 3}, {1, -1, 2, -2, 3}, 2.0);
  EXPECT_NEAR(b.mean_y, 0.6, 1e-12);
  EXPECT_NEAR(b.cov_xy, 4.3, 1e-12);
  EXPECT_NEAR(b.semi_major, 2.0 * std::sqrt(8.6), 1e-9);
  EXPECT_NEAR(b.semi_minor, 0.0, 1e-6);
  EXPECT_NEAR(b.major_angle_deg, 45.0, 1e-9);
  // y = -x: angle -45.
  const auto c = error_ellipse({1, -1, 2}, {-1, 1, -2}, 1.0);
  EXPECT_NEAR(c.major_angle_deg, -45.0, 1e-9);
  EXPECT_THROW(error_ellipse({1, 2}, {1}), std::invalid_argument);
  EXPECT_FALSE(error_ellipse({}, {}).defined());
}

}  // namespace
}  // namespace mpar::projection_report
