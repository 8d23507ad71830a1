// SPDX-License-Identifier: Apache-2.0
#pragma once

// Box-plot and ellipse statistics of error samples (mm). Definitions (also in the README):
// quantiles by linear interpolation between order statistics (h = (n - 1) p, the default of
// numpy and R type 7); std is the sample standard deviation (n - 1; 0 for one sample); whiskers
// are Tukey's: the most extreme samples within whisker_iqr x IQR of the quartiles.

#include <cstddef>
#include <vector>

namespace mpar::projection_report {

/// One axis (x, y or total) of one group.
struct AxisStatistics {
  std::size_t n = 0;        ///< usable samples
  std::size_t missing = 0;  ///< rows of the group that were not usable (never counted as zero error)
  double median = 0, q1 = 0, q3 = 0;
  double whisker_low = 0, whisker_high = 0;  ///< Tukey whisker ends (samples, not fences)
  std::vector<double> outliers;              ///< samples beyond the whiskers, ascending
  double mean = 0, std = 0, p95 = 0, min = 0, max = 0;
  /// n > 0: the other figures are defined (all zero otherwise).
  bool defined() const { return n > 0; }
};

/// Quantile p in [0, 1] of ascending `sorted` (non-empty), linear interpolation (type 7).
double quantile_sorted(const std::vector<double>& sorted, double p);

/// Statistics of `values` (any order, finite); `missing` is carried through. `whisker_iqr` is
/// Tukey's factor (1.5).
AxisStatistics axis_statistics(std::vector<double> values, std::size_t missing, double whisker_iqr = 1.5);

/// The two ellipses of a 2-D error sample: the paper's axis-aligned one (mean +- k std along x
/// and along y, Fig. 12/14/16) and the k-sigma covariance ellipse (principal axes).
struct ErrorEllipse {
  std::size_t n = 0;
  double mean_x = 0, mean_y = 0;
  double std_x = 0, std_y = 0;  ///< sample std (n - 1)
  double cov_xy = 0;            ///< sample covariance (n - 1)
  double sigma = 2.0;           ///< the k of k-sigma
  /// Axis-aligned: semi-axes sigma * std_x and sigma * std_y.
  double aligned_semi_x = 0, aligned_semi_y = 0;
  /// Covariance: semi-axes sigma * sqrt(eigenvalue), major >= minor; the major axis makes
  /// major_angle_deg with +x, counter-clockwise (in (-90, 90]).
  double semi_major = 0, semi_minor = 0, major_angle_deg = 0;
  bool defined() const { return n > 0; }
};

/// The ellipses of the paired samples (x[i], y[i]); x and y have the same length.
ErrorEllipse error_ellipse(const std::vector<double>& x, const std::vector<double>& y, double sigma = 2.0);

}  // namespace mpar::projection_report
