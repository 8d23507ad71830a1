// SPDX-License-Identifier: Apache-2.0
#pragma once

// Check rows -> groups (per run: all, per distance bin, per angle bin, per surface) -> statistics
// -> a report folder: SVG figures in the spirit of the paper's Fig. 11-16, index.html,
// summary.csv and ellipses.csv. Middleware-free.

#include <cstdint>
#include <string>
#include <vector>

#include <mpar/params/param_table.hpp>

#include "mpar/projection_report/check_csv.hpp"
#include "mpar/projection_report/statistics.hpp"

namespace mpar::projection_report {

/// What the report bins by and draws.
struct ReportSettings {
  double distance_bin_m = 0.1;  ///< distance bin width; a row's nominal distance is the nearest multiple
  double angle_bin_deg = 10.0;  ///< angle bin width; nominal = nearest multiple
  std::int64_t figure_width_px = 1100;
  std::int64_t panel_height_px = 300;  ///< height of one box-plot panel (x, y, total stack) or scatter panel
  bool box_plots = true;               ///< Fig. 11 / 13 / 15: box plots per distance, angle and surface
  bool scatter_plots = true;           ///< Fig. 12 / 14 / 16: error scatter with ellipses per distance, angle, surface
  bool truth_plots = true;             ///< measured vs ground-truth error (when truth columns are present)
  bool timeline_plots = true;          ///< median error per check against time, per run (the correction's convergence)
  double whisker_iqr = 1.5;            ///< Tukey's whisker factor
  double ellipse_sigma = 2.0;          ///< ellipses at mean +- this many std
  std::int64_t scatter_max_points = 1500;  ///< points drawn per run and panel (every k-th); statistics use all

  /// Table rules; throws std::invalid_argument listing every violation after `source`.
  void validate(const std::string& source = "") const;
};

/// The settings' parameter table (README "Parameters").
const params::Table<ReportSettings>& report_parameters();

/// How a group was formed.
enum class Dimension { all, distance, angle, surface };
/// "all", "distance", "angle", "surface".
const char* dimension_name(Dimension d);

/// One group of one run and its statistics.
struct GroupStatistics {
  std::string run;
  Dimension dimension = Dimension::all;
  std::string group;                     ///< label: "all", "1.0 m", "-30 deg", "wall"
  std::int64_t bin = 0;                  ///< bin index (nominal / width) for distance and angle; order for surfaces
  double nominal = 0.0;                  ///< nominal distance (m) or angle (deg); 0 otherwise
  std::size_t rows = 0;                  ///< rows in the group (usable + missing)
  std::vector<std::size_t> row_indices;  ///< the group's rows (indices into build_report's input)
  AxisStatistics x, y, total;            ///< error_x_mm, error_y_mm, error_mm of the usable rows
  ErrorEllipse ellipse;                  ///< of (error_x_mm, error_y_mm)
  /// Validation against the simulator: usable rows with truth, and the median / max of
  /// |measured - truth| (the distance between the two error vectors, mm).
  std::size_t truth_n = 0;
  double median_abs_truth_diff_mm = 0.0, max_abs_truth_diff_mm = 0.0;
};

/// Everything the figures and tables show.
struct Report {
  std::vector<std::string> runs;  ///< in order of first appearance
  std::vector<GroupStatistics>
      groups;  ///< per run: all, distances ascending, angles ascending, surfaces by first appearance
  std::size_t rows = 0;
  std::size_t rows_without_pose = 0;  ///< rows with an empty distance_m or angle_deg (in no such bin)
  std::size_t truth_rows = 0;         ///< usable rows with truth over all runs
  /// Median and max of |measured - truth| (mm) over those rows (0 when there are none).
  double median_abs_truth_diff_mm = 0.0, max_abs_truth_diff_mm = 0.0;
  std::vector<std::string> sources;  ///< the CSV files (CheckRow::source), in order of first appearance

  /// The group, or null.
  const GroupStatistics* find(const std::string& run, Dimension d, const std::string& group) const;
};

/// Nearest-multiple bin index of `value` for `width` (> 0).
std::int64_t bin_index(double value, double width);
/// "1.0 m" for distance, "-30 deg" for angle: the nominal with the width's decimals.
std::string bin_label(Dimension d, std::int64_t bin, double width);

/// Groups and statistics (settings validated first).
Report build_report(const std::vector<CheckRow>& rows, const ReportSettings& settings);

/// The files of a written report, relative to its folder.
struct ReportFiles {
  std::vector<std::string> figures;  ///< SVG files
  std::vector<std::string> tables;   ///< summary.csv, ellipses.csv
  std::string index = "index.html";
};

/// Writes the report folder `out_dir` (created if missing; files in it are overwritten).
/// Throws std::runtime_error when a file cannot be written.
ReportFiles write_report(const Report& report, const std::vector<CheckRow>& rows, const ReportSettings& settings,
                         const std::string& out_dir);

/// summary.csv: one row per run x dimension x group x axis with the statistics.
std::string summary_csv(const Report& report);
/// ellipses.csv: one row per run x dimension x group with both ellipses.
std::string ellipses_csv(const Report& report);

}  // namespace mpar::projection_report
