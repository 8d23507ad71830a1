// SPDX-License-Identifier: Apache-2.0
#pragma once
// Error statistics and the per-method, per-bucket table the evaluator prints and writes as CSV.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mpar::projection_evaluator {

/// The p-quantile (p in [0, 1]) of `values` with linear interpolation between the two nearest
/// ranks (rank p·(n-1), as numpy's default); NaN for an empty set.
double percentile(std::vector<double> values, double p);

/// Median, 95th percentile and maximum of a set of errors in metres.
struct ErrorStats {
  std::size_t points = 0;
  double median_m = 0.0;  ///< NaN when points == 0 (also p95_m, max_m)
  double p95_m = 0.0;
  double max_m = 0.0;
};

/// Statistics of `errors_m` (any order); an empty set gives points 0 and NaN figures.
ErrorStats error_stats(const std::vector<double>& errors_m);

/// One row of the table: the errors of `method` in one bucket of one grouping (`by`).
struct TableRow {
  std::string method;  ///< tracking topic, e.g. "pose/tracking"
  std::string by;      ///< grouping: "all", "distance", "angle", "plane"
  std::string bucket;  ///< e.g. "100cm", "+20deg", "wall_a"; "all" for the total
  ErrorStats stats;
};

/// Accumulates errors per method and per bucket and formats them. Rows are ordered by method,
/// grouping and bucket name (string order), so output does not depend on arrival order.
class ErrorTable {
 public:
  /// Adds one error to a bucket. Call add(method, "all", "all", e) once per point for the
  /// totals, and once per other grouping (distance, angle, plane).
  void add(const std::string& method, const std::string& by, const std::string& bucket, double error_m);
  /// Every non-empty bucket, in table order.
  std::vector<TableRow> rows() const;
  /// The printed table: a header, then "method by bucket points median_mm p95_mm max_mm" rows.
  std::string format() const;
  /// The same rows as CSV with the header "method,by,bucket,points,median_mm,p95_mm,max_mm"
  /// (figures in millimetres, 6 significant digits).
  std::string csv() const;
  /// Median and p95 in metres of `method` over everything; nullopt if nothing was added.
  std::optional<std::pair<double, double>> summary(const std::string& method) const;

 private:
  std::map<std::string, std::map<std::string, std::map<std::string, std::vector<double>>>> errors_m_;
};

}  // namespace mpar::projection_evaluator
