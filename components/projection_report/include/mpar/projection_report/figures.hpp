// SPDX-License-Identifier: Apache-2.0
#pragma once

// The report's figures (SVG) and its HTML page. Every element that shows a number carries it as
// data attributes (data-*-mm in mm), and every axis its value and pixel range, so a reader can
// check a figure against the CSV without trusting the drawing:
// - box plots: <g class="box" data-run data-dimension data-group data-axis data-n data-missing
//   data-median-mm data-q1-mm data-q3-mm data-whisker-low-mm data-whisker-high-mm data-mean-mm
//   data-outliers> holding <rect class="iqr">, <line class="median">, <line class="whisker">,
//   <circle class="outlier" data-value-mm>; each panel's <g class="axis" data-axis="y"
//   data-value-lo data-value-hi data-px-lo data-px-hi> (linear; px-lo is value-lo's pixel);
// - scatters: <g class="panel" data-dimension data-group> with x and y axes, <circle class="point"
//   data-run data-x-mm data-y-mm>, <ellipse class="cov-ellipse" ...> and <ellipse
//   class="aligned-ellipse" ...> with the centre, semi-axes, angle and sigma;
// - truth: <svg data-median-abs-diff-mm data-n> and per panel points with data-truth-mm,
//   data-measured-mm and a <line class="identity">;
// - timeline: <circle class="check" data-run data-check data-time-s data-n data-missing
//   data-median-mm data-corrections> and <line class="correction-applied" data-run data-time-s>.

#include <string>
#include <vector>

#include "mpar/projection_report/report.hpp"

namespace mpar::projection_report {

/// One figure of the report.
struct Figure {
  std::string file;     ///< e.g. "box_distance.svg"
  std::string title;    ///< shown in the SVG and the HTML
  std::string caption;  ///< one paragraph for the HTML
  std::string svg;      ///< the document
};

/// Box plots of x, y and total error (three stacked panels), one box group per bin of
/// `dimension` (distance, angle or surface) with the runs side by side (the paper's Fig. 11/13/15).
std::string box_plot_svg(const Report& report, Dimension dimension, const ReportSettings& settings);

/// Error scatter (x error against y error, equal scales) with both ellipses per run, one panel per
/// bin of `dimension` (Fig. 12 bottom, 14, 16).
std::string scatter_svg(const Report& report, const std::vector<CheckRow>& rows, Dimension dimension,
                        const ReportSettings& settings);

/// Camera-measured against ground-truth error in x and in y with the 1:1 line; the title gives
/// the median |measured - truth| (issue 14's validation). Empty when no usable row has truth.
std::string truth_svg(const Report& report, const std::vector<CheckRow>& rows, const ReportSettings& settings);

/// One check of one run as the timeline shows it.
struct CheckPoint {
  std::string run;
  std::int64_t check = 0;
  double time_s = 0.0;             ///< stamp_ns of the check minus the run's first, in s
  std::size_t n = 0, missing = 0;  ///< usable and missing marks of the check
  double median_mm = 0.0;          ///< median total error of its usable marks (n > 0)
  std::int64_t corrections_applied = 0;
  std::string correction_state;
};

/// Per run (in report order) and check (ascending stamp): the checks' median total error.
std::vector<CheckPoint> check_points(const Report& report, const std::vector<CheckRow>& rows);

/// Median total error per check against time, a line per run, the checks where the run's
/// corrections_applied grew marked (issue 14's convergence of the correction, runs side by side).
std::string timeline_svg(const Report& report, const std::vector<CheckRow>& rows, const ReportSettings& settings);

/// The figures the settings ask for and the data allows (none without rows).
std::vector<Figure> render_figures(const Report& report, const std::vector<CheckRow>& rows,
                                   const ReportSettings& settings);

/// index.html: self-contained (inline style), well-formed XML; tables per run, "paper vs ours",
/// the figures (referenced by file name, in the same folder).
std::string index_html(const Report& report, const std::vector<Figure>& figures, const ReportSettings& settings);

}  // namespace mpar::projection_report
