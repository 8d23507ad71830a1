// SPDX-License-Identifier: Apache-2.0
#pragma once

// One check's result as it is published and written: per mark where it was planned, drawn and
// measured, its error and outcome, and the ground truth beside it when the simulator gives one;
// and the CSV the experiments' report reads (docs in the component README, "CSV"). Middleware-free.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <mpar/outcome/outcome.hpp>
#include <mpar/projection_check/check_settings.hpp>
#include <mpar/projection_check/world_mapping.hpp>

namespace mpar::projection_check {

/// What a mark is.
enum class MarkKind : std::uint8_t {
  dot,         ///< a projected dot
  tag_corner,  ///< a corner of the projected AprilTag
};

/// "dot" or "tag_corner".
const char* kind_name(MarkKind kind);

/// One mark of one check.
struct MarkRecord {
  std::string surface;
  SurfaceMapping mapping = SurfaceMapping::homography;
  MarkKind kind = MarkKind::dot;
  int mark = 0;                     ///< index within its kind on the surface
  Eigen::Vector2d planned_m{0, 0};  ///< surface frame
  /// The first failure on the way (not drawn, not found, not mapped); usable: measured.
  Outcome outcome;
  Eigen::Vector2d projector_px{0, 0};  ///< where it was drawn; meaningful when drawn
  bool drawn = false;
  Eigen::Vector2d measured_m{0, 0};  ///< meaningful when outcome.usable()
  double error_x_mm = 0.0;           ///< measured - planned, meaningful when outcome.usable()
  double error_y_mm = 0.0;
  double error_mm = 0.0;
  /// Ground truth (where the true projector put the drawn mark) - planned, mm; empty without.
  std::optional<Eigen::Vector2d> truth_error_mm;
  /// The projector's distance along its axis to this surface and its view angle (tracked pose);
  /// NaN when the axis misses the surface.
  double distance_m = 0.0;
  double angle_deg = 0.0;
};

/// One check.
struct CheckRecord {
  std::string run;
  std::uint64_t check = 0;
  std::int64_t stamp_ns = 0;  ///< of the camera frame that showed the marks
  /// ok when at least one mark was measured; else why none was (the marks carry their own reasons).
  Outcome outcome;
  std::vector<MarkRecord> marks;
  std::string correction_state = "off";
  int corrections_applied = 0;
};

/// Statistics of the measured marks only (never counting a missing one as zero).
ErrorSummary summarise(const CheckRecord& record);
/// Median of |camera-measured error - ground-truth error| over the marks that have both; NaN if none.
double median_measurement_error_mm(const CheckRecord& record);

/// The CSV's header line (with its line break): the columns the report reads.
const std::string& csv_header();
/// One line per mark (each with its line break); empty cells where a value is not meaningful.
std::string csv_rows(const CheckRecord& record);
/// A CSV cell: quoted (quotes doubled) when it holds a comma, a quote or a line break.
std::string csv_cell(const std::string& text);

}  // namespace mpar::projection_check
