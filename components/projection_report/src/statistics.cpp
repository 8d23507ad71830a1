// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_report/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpar::projection_report {

double quantile_sorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("quantile of an empty sample");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * std::clamp(p, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

namespace {

// Mean and sample std in two passes (one pass loses digits when the mean is large against the spread).
void mean_std(const std::vector<double>& v, double& mean, double& std) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v) ss += (x - mean) * (x - mean);
  std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
}

}  // namespace

AxisStatistics axis_statistics(std::vector<double> values, std::size_t missing, double whisker_iqr) {
  AxisStatistics s;
  s.n = values.size();
  s.missing = missing;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  s.q1 = quantile_sorted(values, 0.25);
  s.median = quantile_sorted(values, 0.5);
  s.q3 = quantile_sorted(values, 0.75);
  s.p95 = quantile_sorted(values, 0.95);
  mean_std(values, s.mean, s.std);
  const double iqr = s.q3 - s.q1;
  const double lo_fence = s.q1 - whisker_iqr * iqr;
  const double hi_fence = s.q3 + whisker_iqr * iqr;
  // The quartiles lie between samples, so at least one sample is inside each fence.
  s.whisker_low = s.q1;
  s.whisker_high = s.q3;
  for (const double v : values) {
    if (v >= lo_fence) {
      s.whisker_low = std::min(v, s.q1);
      break;
    }
  }
  for (auto it = values.rbegin(); it != values.rend(); ++it) {
    if (*it <= hi_fence) {
      s.whisker_high = std::max(*it, s.q3);
      break;
    }
  }
  for (const double v : values) {
    if (v < lo_fence || v > hi_fence) s.outliers.push_back(v);
  }
  return s;
}

ErrorEllipse error_ellipse(const std::vector<double>& x, const std::vector<double>& y, double sigma) {
  if (x.size() != y.size()) throw std::invalid_argument("error_ellipse: x and y differ in length");
  ErrorEllipse e;
  e.n = x.size();
  e.sigma = sigma;
  if (x.empty()) return e;
  mean_std(x, e.mean_x, e.std_x);
  mean_std(y, e.mean_y, e.std_y);
  double sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - e.mean_x) * (y[i] - e.mean_y);
  e.cov_xy = x.size() > 1 ? sxy / static_cast<double>(x.size() - 1) : 0.0;
  e.aligned_semi_x = sigma * e.std_x;
  e.aligned_semi_y = sigma * e.std_y;
  // Eigen-decomposition of the symmetric 2x2 covariance in closed form.
  const double a = e.std_x * e.std_x, d = e.std_y * e.std_y, b = e.cov_xy;
  const double mid = 0.5 * (a + d);
  const double rad = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  const double l1 = mid + rad, l2 = std::max(mid - rad, 0.0);
  e.semi_major = sigma * std::sqrt(l1);
  e.semi_minor = sigma * std::sqrt(l2);
  double angle = 0.5 * std::atan2(2.0 * b, a - d) * 180.0 / M_PI;  // in (-90, 90]
  if (angle <= -90.0) angle += 180.0;
  e.major_angle_deg = angle;
  return e;
}

}  // namespace mpar::projection_report
