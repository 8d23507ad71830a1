// SPDX-License-Identifier: Apache-2.0
#include <string>
#include <vector>

#include "mpar/projection_report/report.hpp"

namespace mpar::projection_report {

const params::Table<ReportSettings>& report_parameters() {
  using S = ReportSettings;
  static const params::Table<S> table = {
      params::field("distance_bin_m", &S::distance_bin_m, "m",
                    "width of a distance bin; a check's nominal distance is the nearest multiple (the paper: 10 cm)")
          .above(0.0)
          .at_most(10.0),
      params::field("angle_bin_deg", &S::angle_bin_deg, "deg",
                    "width of an angle bin; nominal = nearest multiple (the paper's angles are 10 deg or more apart)")
          .above(0.0)
          .at_most(180.0),
      params::field("figure_width_px", &S::figure_width_px, "px", "width of every figure").range(400, 10000),
      params::field("panel_height_px", &S::panel_height_px, "px",
                    "height of one panel (a box-plot axis, a scatter cell): taller separates close values")
          .range(150, 5000),
      params::field("box_plots", &S::box_plots, "",
                    "write the box plots per distance, angle and surface (Fig. 11, 13, 15)"),
      params::field("scatter_plots", &S::scatter_plots, "",
                    "write the error scatters with ellipses per distance, angle and surface (Fig. 12, 14, 16)"),
      params::field("truth_plots", &S::truth_plots, "",
                    "write camera-measured vs ground-truth error when the CSV has truth (the sim validation)"),
      params::field("timeline_plots", &S::timeline_plots, "",
                    "write the median error of each check against its time per run, with the corrections applied"),
      params::field("whisker_iqr", &S::whisker_iqr, "",
                    "box-plot whiskers reach the farthest sample within this many IQR of the quartiles (Tukey: 1.5)")
          .range(0.0, 100.0),
      params::field("ellipse_sigma", &S::ellipse_sigma, "",
                    "ellipses drawn at mean +- this many standard deviations (the paper: 2)")
          .above(0.0)
          .at_most(10.0),
      params::field("scatter_max_points", &S::scatter_max_points, "",
                    "points drawn per run and scatter panel (every k-th beyond it): smaller files; statistics use all")
          .range(10, 10000000),
  };
  return table;
}

void ReportSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(report_parameters(), *this);
  params::throw_if_any(source.empty() ? "projection report settings" : source, errors);
}

}  // namespace mpar::projection_report
