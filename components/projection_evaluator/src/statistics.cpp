// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_evaluator/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mpar::projection_evaluator {

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double pos = p * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (values[hi] - values[lo]) * (pos - static_cast<double>(lo));
}

ErrorStats error_stats(const std::vector<double>& errors_m) {
  ErrorStats s;
  s.points = errors_m.size();
  if (errors_m.empty()) {
    s.median_m = s.p95_m = s.max_m = NAN;
    return s;
  }
  s.median_m = percentile(errors_m, 0.5);
  s.p95_m = percentile(errors_m, 0.95);
  s.max_m = *std::max_element(errors_m.begin(), errors_m.end());
  return s;
}

void ErrorTable::add(const std::string& method, const std::string& by, const std::string& bucket, double error_m) {
  errors_m_[method][by][bucket].push_back(error_m);
}

std::vector<TableRow> ErrorTable::rows() const {
  std::vector<TableRow> out;
  for (const auto& [method, groupings] : errors_m_) {
    for (const auto& [by, buckets] : groupings) {
      for (const auto& [bucket, errors] : buckets) out.push_back({method, by, bucket, error_stats(errors)});
    }
  }
  return out;
}

std::string ErrorTable::format() const {
  std::ostringstream s;
  char line[160];
  std::snprintf(line, sizeof line, "%-12s %-10s %-10s %8s %10s %10s %10s\n", "method", "by", "bucket", "points",
                "median_mm", "p95_mm", "max_mm");
  s << line;
  for (const auto& r : rows()) {
    std::snprintf(line, sizeof line, "%-12s %-10s %-10s %8zu %10.2f %10.2f %10.2f\n", r.method.c_str(), r.by.c_str(),
                  r.bucket.c_str(), r.stats.points, 1e3 * r.stats.median_m, 1e3 * r.stats.p95_m, 1e3 * r.stats.max_m);
    s << line;
  }
  return s.str();
}

std::string ErrorTable::csv() const {
  std::ostringstream s;
  s << "method,by,bucket,points,median_mm,p95_mm,max_mm\n";
  for (const auto& r : rows()) {
    s << r.method << ',' << r.by << ',' << r.bucket << ',' << r.stats.points << ',' << 1e3 * r.stats.median_m << ','
      << 1e3 * r.stats.p95_m << ',' << 1e3 * r.stats.max_m << '\n';
  }
  return s.str();
}

std::optional<std::pair<double, double>> ErrorTable::summary(const std::string& method) const {
  const auto m = errors_m_.find(method);
  if (m == errors_m_.end()) return std::nullopt;
  const auto all = m->second.find("all");
  if (all == m->second.end() || all->second.count("all") == 0) return std::nullopt;
  const auto& errors = all->second.at("all");
  return std::make_pair(percentile(errors, 0.5), percentile(errors, 0.95));
}

}  // namespace mpar::projection_evaluator
