// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/check_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mpar::projection_check {
namespace {

std::string number(double v, const char* format) {
  if (!std::isfinite(v)) return {};
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

const char* kind_name(MarkKind kind) { return kind == MarkKind::dot ? "dot" : "tag_corner"; }

ErrorSummary summarise(const CheckRecord& record) {
  std::vector<MarkError> errors;
  for (const MarkRecord& m : record.marks) {
    MarkError e;
    e.outcome = m.outcome;
    e.index = m.mark;
    e.planned_m = m.planned_m;
    e.measured_m = m.measured_m;
    e.error_x_mm = m.error_x_mm;
    e.error_y_mm = m.error_y_mm;
    e.error_mm = m.error_mm;
    errors.push_back(e);
  }
  return summarise(errors);
}

double median_measurement_error_mm(const CheckRecord& record) {
  std::vector<double> d;
  for (const MarkRecord& m : record.marks) {
    if (!m.outcome.usable() || !m.truth_error_mm) continue;
    d.push_back((Eigen::Vector2d(m.error_x_mm, m.error_y_mm) - *m.truth_error_mm).norm());
  }
  if (d.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

const std::string& csv_header() {
  static const std::string h =
      "run,check,stamp_ns,surface,mapping,distance_m,angle_deg,mark,kind,planned_x_m,planned_y_m,outcome,reason,"
      "measured_x_m,measured_y_m,error_x_mm,error_y_mm,error_mm,truth_error_x_mm,truth_error_y_mm,truth_error_mm,"
      "correction_state,corrections_applied\n";
  return h;
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_rows(const CheckRecord& r) {
  std::string out;
  for (const MarkRecord& m : r.marks) {
    const bool measured = m.outcome.usable();
    std::string row = csv_cell(r.run) + "," + std::to_string(r.check) + "," + std::to_string(r.stamp_ns) + "," +
                      csv_cell(m.surface) + "," + mapping_name(m.mapping) + "," + number(m.distance_m, "%.4f") + "," +
                      number(m.angle_deg, "%.3f") + "," + std::to_string(m.mark) + "," + kind_name(m.kind) + "," +
                      number(m.planned_m.x(), "%.6f") + "," + number(m.planned_m.y(), "%.6f") + "," +
                      code_name(m.outcome.code) + "," + csv_cell(m.outcome.ok() ? std::string() : m.outcome.detail) +
                      ",";
    if (measured) {
      row += number(m.measured_m.x(), "%.6f") + "," + number(m.measured_m.y(), "%.6f") + "," +
             number(m.error_x_mm, "%.4f") + "," + number(m.error_y_mm, "%.4f") + "," + number(m.error_mm, "%.4f") + ",";
    } else {
      row += ",,,,,";
    }
    if (m.truth_error_mm) {
      row += number(m.truth_error_mm->x(), "%.4f") + "," + number(m.truth_error_mm->y(), "%.4f") + "," +
             number(m.truth_error_mm->norm(), "%.4f") + ",";
    } else {
      row += ",,,";
    }
    row += csv_cell(r.correction_state) + "," + std::to_string(r.corrections_applied) + "\n";
    out += row;
  }
  return out;
}

}  // namespace mpar::projection_check
