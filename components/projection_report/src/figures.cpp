// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "mpar/projection_report/svg.hpp"

namespace mpar::projection_report {

namespace {

// Distinct on white and for the common colour-vision deficiencies (Tableau 10).
const char* const kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string colour(std::size_t run) { return kPalette[run % (sizeof kPalette / sizeof kPalette[0])]; }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// A short tick label: as few decimals as the step needs.
std::string tick_label(double v, double step) {
  int d = 0;
  while (d < 6 && std::abs(step * std::pow(10.0, d) - std::round(step * std::pow(10.0, d))) > 1e-6) ++d;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", d, v == 0.0 ? 0.0 : v);
  return buf;
}

const char* dimension_title(Dimension d) {
  switch (d) {
    case Dimension::distance: return "distance";
    case Dimension::angle: return "angle";
    case Dimension::surface: return "surface";
    case Dimension::all: return "run";
  }
  return "";
}

std::string dimension_axis_label(Dimension d) {
  switch (d) {
    case Dimension::distance: return "distance to the surface (bin nominal)";
    case Dimension::angle: return "projection angle (bin nominal)";
    case Dimension::surface: return "surface";
    case Dimension::all: return "";
  }
  return "";
}

/// The bins of `d` over all runs, ascending: (bin, label).
std::vector<std::pair<std::int64_t, std::string>> bins_of(const Report& report, Dimension d) {
  std::map<std::int64_t, std::string> bins;
  for (const auto& g : report.groups) {
    if (g.dimension == d) bins.emplace(g.bin, g.group);
  }
  return {bins.begin(), bins.end()};
}

std::size_t run_index(const Report& report, const std::string& run) {
  return static_cast<std::size_t>(std::find(report.runs.begin(), report.runs.end(), run) - report.runs.begin());
}

/// Opens an axis group carrying its value and pixel ranges (what the tests map the drawing back
/// through) and returns its ticks; x_axis and y_axis draw the rest.
std::vector<double> open_axis(SvgWriter& svg, const LinearAxis& axis, const char* name, const std::string& unit) {
  svg.open("g", {{"class", "axis"},
                 {"data-axis", name},
                 {"data-unit", unit},
                 {"data-value-lo", num(axis.value_lo())},
                 {"data-value-hi", num(axis.value_hi())},
                 {"data-px-lo", num(axis.px_lo())},
                 {"data-px-hi", num(axis.px_hi())}});
  return nice_ticks(axis.value_lo(), axis.value_hi());
}

/// A vertical value axis with grid lines, ticks and a rotated label.
void y_axis(SvgWriter& svg, const LinearAxis& axis, double left, double right, const std::string& label) {
  const auto ticks = open_axis(svg, axis, "y", "mm");
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (const double t : ticks) {
    const double y = axis.to_px(t);
    svg.open("g", {{"class", "tick"}, {"data-value", num(t)}});
    svg.element("line", {{"x1", px(left)},
                         {"y1", px(y)},
                         {"x2", px(right)},
                         {"y2", px(y)},
                         {"stroke", t == 0.0 ? "#888888" : "#e4e4e4"},
                         {"stroke-width", "1"}});
    svg.text(left - 6, y + 4, tick_label(t, step), {{"text-anchor", "end"}});
    svg.close();
  }
  svg.element(
      "line",
      {{"x1", px(left)}, {"y1", px(axis.px_lo())}, {"x2", px(left)}, {"y2", px(axis.px_hi())}, {"stroke", "black"}});
  const double mid = 0.5 * (axis.px_lo() + axis.px_hi());
  svg.text(left - 52, mid, label,
           {{"class", "axis-label"},
            {"text-anchor", "middle"},
            {"transform", "rotate(-90 " + px(left - 52) + " " + px(mid) + ")"}});
  svg.close();
}

/// A horizontal value axis with grid lines, ticks and a label.
void x_axis(SvgWriter& svg, const LinearAxis& axis, double top, double bottom, const std::string& label,
            const std::string& unit = "mm") {
  const auto ticks = open_axis(svg, axis, "x", unit);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (const double t : ticks) {
    const double x = axis.to_px(t);
    svg.open("g", {{"class", "tick"}, {"data-value", num(t)}});
    svg.element("line", {{"x1", px(x)},
                         {"y1", px(top)},
                         {"x2", px(x)},
                         {"y2", px(bottom)},
                         {"stroke", t == 0.0 ? "#888888" : "#e4e4e4"},
                         {"stroke-width", "1"}});
    svg.text(x, bottom + 14, tick_label(t, step), {{"text-anchor", "middle"}});
    svg.close();
  }
  svg.element("line", {{"x1", px(axis.px_lo())},
                       {"y1", px(bottom)},
                       {"x2", px(axis.px_hi())},
                       {"y2", px(bottom)},
                       {"stroke", "black"}});
  svg.text(0.5 * (axis.px_lo() + axis.px_hi()), bottom + 30, label,
           {{"class", "axis-label"}, {"text-anchor", "middle"}});
  svg.close();
}

/// The run legend in one row from (x, y); `extra` items are (label, dash pattern) line samples.
void legend(SvgWriter& svg, const Report& report, double x, double y,
            const std::vector<std::pair<std::string, std::string>>& extra = {},
            const std::vector<std::string>& run_notes = {}) {
  svg.open("g", {{"class", "legend"}});
  for (std::size_t k = 0; k < report.runs.size(); ++k) {
    const std::string label = report.runs[k] + (k < run_notes.size() ? run_notes[k] : std::string());
    svg.open("g", {{"class", "legend-item"}, {"data-run", report.runs[k]}, {"data-colour", colour(k)}});
    svg.element("rect", {{"x", px(x)}, {"y", px(y - 10)}, {"width", "12"}, {"height", "12"}, {"fill", colour(k)}});
    svg.text(x + 16, y, label);
    svg.close();
    x += 36 + 7.0 * static_cast<double>(label.size());
  }
  for (const auto& [label, dash] : extra) {
    svg.open("g", {{"class", "legend-item"}});
    Attributes line = {{"x1", px(x)},     {"y1", px(y - 4)},   {"x2", px(x + 24)},
                       {"y2", px(y - 4)}, {"stroke", "black"}, {"stroke-width", "1.5"}};
    if (!dash.empty()) line.emplace_back("stroke-dasharray", dash);
    svg.element("line", line);
    svg.text(x + 30, y, label);
    svg.close();
    x += 50 + 7.0 * static_cast<double>(label.size());
  }
  svg.close();
}

const AxisStatistics& axis_of(const GroupStatistics& g, int axis) {
  return axis == 0 ? g.x : axis == 1 ? g.y : g.total;
}
const char* const kAxisNames[] = {"x", "y", "total"};
const char* const kAxisTitles[] = {"x error (mm)", "y error (mm)", "total error (mm)"};

}  // namespace

std::string box_plot_svg(const Report& report, Dimension d, const ReportSettings& s) {
  const auto bins = bins_of(report, d);
  const double W = static_cast<double>(s.figure_width_px), H = static_cast<double>(s.panel_height_px);
  const double top = 60.0, left = 80.0, right = W - 20.0;
  const double height = top + 3.0 * H + 10.0;
  const std::string title = std::string("Projection error per ") + dimension_title(d) + ": x, y and total (box plots)";
  SvgWriter svg(W, height, {{"class", "box-plot"}, {"data-dimension", dimension_name(d)}});
  svg.text(W / 2, 22, title,
           {{"class", "title"}, {"text-anchor", "middle"}, {"font-size", "16"}, {"font-weight", "bold"}});
  legend(svg, report, left, 46);
  const double nb = static_cast<double>(std::max<std::size_t>(bins.size(), 1));
  const double nr = static_cast<double>(std::max<std::size_t>(report.runs.size(), 1));
  const double slot_w = (right - left) / nb;
  const double box_slot = slot_w * 0.8 / nr;
  const double box_w = std::min(box_slot * 0.7, 60.0);
  for (int axis = 0; axis < 3; ++axis) {
    const double by = top + axis * H;
    const double pt = by + 28.0, pb = by + H - 50.0;
    // One scale for all runs and bins of this panel; zero always shown.
    double lo = 0.0, hi = 0.0;
    for (const auto& g : report.groups) {
      if (g.dimension != d) continue;
      const AxisStatistics& a = axis_of(g, axis);
      if (!a.defined()) continue;
      lo = std::min(lo, a.min);
      hi = std::max(hi, a.max);
    }
    const auto range = nice_range(lo, hi);
    const LinearAxis ya(range.first, range.second, pb, pt);
    svg.open("g", {{"class", "panel"}, {"data-axis", kAxisNames[axis]}});
    svg.text(left, by + 18,
             std::string(kAxisTitles[axis]).substr(0, std::string(kAxisTitles[axis]).find(" (")) + " per " +
                 dimension_title(d),
             {{"font-weight", "bold"}});
    y_axis(svg, ya, left, right, kAxisTitles[axis]);
    // Categorical x axis: one slot per bin.
    svg.open("g", {{"class", "axis"}, {"data-axis", "x"}, {"data-kind", "category"}});
    svg.element("line", {{"x1", px(left)}, {"y1", px(pb)}, {"x2", px(right)}, {"y2", px(pb)}, {"stroke", "black"}});
    for (std::size_t j = 0; j < bins.size(); ++j) {
      const double cx = left + slot_w * (static_cast<double>(j) + 0.5);
      svg.open("g", {{"class", "tick"}, {"data-group", bins[j].second}});
      svg.text(cx, pb + 15, bins[j].second, {{"text-anchor", "middle"}});
      svg.close();
      if (j > 0) {
        svg.element("line", {{"x1", px(cx - slot_w / 2)},
                             {"y1", px(pt)},
                             {"x2", px(cx - slot_w / 2)},
                             {"y2", px(pb)},
                             {"stroke", "#cccccc"},
                             {"stroke-dasharray", "2 3"}});
      }
    }
    svg.text(0.5 * (left + right), pb + 44, dimension_axis_label(d),
             {{"class", "axis-label"}, {"text-anchor", "middle"}});
    svg.close();
    for (const auto& g : report.groups) {
      if (g.dimension != d) continue;
      const std::size_t j = static_cast<std::size_t>(
          std::find_if(bins.begin(), bins.end(), [&](const auto& b) { return b.first == g.bin; }) - bins.begin());
      const std::size_t k = run_index(report, g.run);
      const double cx =
          left + slot_w * (static_cast<double>(j) + 0.5) + (static_cast<double>(k) - (nr - 1.0) / 2.0) * box_slot;
      const AxisStatistics& a = axis_of(g, axis);
      Attributes attrs = {{"class", "box"},
                          {"data-run", g.run},
                          {"data-dimension", dimension_name(d)},
                          {"data-group", g.group},
                          {"data-axis", kAxisNames[axis]},
                          {"data-n", std::to_string(a.n)},
                          {"data-missing", std::to_string(a.missing)}};
      if (a.defined()) {
        attrs.insert(attrs.end(), {{"data-median-mm", num(a.median)},
                                   {"data-q1-mm", num(a.q1)},
                                   {"data-q3-mm", num(a.q3)},
                                   {"data-whisker-low-mm", num(a.whisker_low)},
                                   {"data-whisker-high-mm", num(a.whisker_high)},
                                   {"data-mean-mm", num(a.mean)},
                                   {"data-std-mm", num(a.std)},
                                   {"data-outliers", std::to_string(a.outliers.size())}});
      }
      svg.open("g", attrs);
      const std::string c = colour(k);
      // Usable / missing marks under each box, in the run's colour (the same on every panel).
      svg.text(cx, pb + 28, std::to_string(a.n) + "/" + std::to_string(a.missing),
               {{"class", "count"}, {"text-anchor", "middle"}, {"font-size", "8"}, {"fill", c}});
      if (!a.defined()) {
        // Every mark of the group missing: say so where the box would be, never draw a zero.
        svg.text(cx, pb - 6, "all missing",
                 {{"class", "all-missing"},
                  {"font-size", "9"},
                  {"fill", c},
                  {"transform", "rotate(-90 " + px(cx + 3) + " " + px(pb - 6) + ")"},
                  {"dx", "3"}});
        svg.close();
        continue;
      }
      const double yq1 = ya.to_px(a.q1), yq3 = ya.to_px(a.q3);
      svg.element("line", {{"class", "whisker"},
                           {"x1", px(cx)},
                           {"y1", px(yq3)},
                           {"x2", px(cx)},
                           {"y2", px(ya.to_px(a.whisker_high))},
                           {"stroke", c}});
      svg.element("line", {{"class", "whisker"},
                           {"x1", px(cx)},
                           {"y1", px(yq1)},
                           {"x2", px(cx)},
                           {"y2", px(ya.to_px(a.whisker_low))},
                           {"stroke", c}});
      for (const double w : {a.whisker_low, a.whisker_high}) {
        svg.element("line", {{"class", "cap"},
                             {"x1", px(cx - box_w / 4)},
                             {"y1", px(ya.to_px(w))},
                             {"x2", px(cx + box_w / 4)},
                             {"y2", px(ya.to_px(w))},
                             {"stroke", c}});
      }
      svg.element("rect", {{"class", "iqr"},
                           {"x", px(cx - box_w / 2)},
                           {"y", px(yq3)},
                           {"width", px(box_w)},
                           {"height", px(std::max(yq1 - yq3, 0.5))},
                           {"fill", c},
                           {"fill-opacity", "0.35"},
                           {"stroke", c}});
      svg.element("line", {{"class", "median"},
                           {"x1", px(cx - box_w / 2)},
                           {"y1", px(ya.to_px(a.median))},
                           {"x2", px(cx + box_w / 2)},
                           {"y2", px(ya.to_px(a.median))},
                           {"stroke", "black"},
                           {"stroke-width", "2"}});
      for (const double o : a.outliers) {
        svg.element("circle", {{"class", "outlier"},
                               {"data-value-mm", num(o)},
                               {"cx", px(cx)},
                               {"cy", px(ya.to_px(o))},
                               {"r", "2.5"},
                               {"fill", "none"},
                               {"stroke", c}});
      }
      svg.close();
    }
    svg.close();
  }
  return svg.str();
}

namespace {

/// Usable rows of a group, every k-th so that at most `max_points` remain.
std::vector<std::size_t> drawn_rows(const GroupStatistics& g, const std::vector<CheckRow>& rows,
                                    std::int64_t max_points) {
  std::vector<std::size_t> usable;
  for (const std::size_t i : g.row_indices) {
    if (rows[i].usable()) usable.push_back(i);
  }
  const std::size_t cap = static_cast<std::size_t>(max_points);
  if (usable.size() <= cap) return usable;
  std::vector<std::size_t> out;
  const double stride = static_cast<double>(usable.size()) / static_cast<double>(cap);
  for (std::size_t k = 0; k < cap; ++k)
    out.push_back(usable[static_cast<std::size_t>(static_cast<double>(k) * stride)]);
  return out;
}

}  // namespace

std::string scatter_svg(const Report& report, const std::vector<CheckRow>& rows, Dimension d, const ReportSettings& s) {
  const auto bins = bins_of(report, d);
  const double W = static_cast<double>(s.figure_width_px), H = static_cast<double>(s.panel_height_px);
  const std::size_t cols = std::max<std::size_t>(1, std::min<std::size_t>(bins.size(), 3));
  const std::size_t grid_rows = (std::max<std::size_t>(bins.size(), 1) + cols - 1) / cols;
  const double cell_w = (W - 20.0) / static_cast<double>(cols);
  const double side = std::max(60.0, std::min(cell_w - 100.0, H - 70.0));
  const double top = 70.0, cell_h = side + 80.0;
  const double height = top + static_cast<double>(grid_rows) * cell_h + 10.0;

  // One symmetric scale, equal in x and y, for every panel: the drawn points and the ellipses.
  double r = 0.0;
  std::map<std::pair<std::string, std::int64_t>, std::vector<std::size_t>> drawn;
  for (const auto& g : report.groups) {
    if (g.dimension != d) continue;
    auto& pts = drawn[{g.run, g.bin}] = drawn_rows(g, rows, s.scatter_max_points);
    for (const std::size_t i : pts) r = std::max({r, std::abs(*rows[i].error_x_mm), std::abs(*rows[i].error_y_mm)});
    if (g.ellipse.defined()) {
      const double reach = std::max({g.ellipse.semi_major, g.ellipse.aligned_semi_x, g.ellipse.aligned_semi_y});
      r = std::max({r, std::abs(g.ellipse.mean_x) + reach, std::abs(g.ellipse.mean_y) + reach});
    }
  }
  const auto range = nice_range(-r, r, 4);
  const double lim = std::max(std::abs(range.first), std::abs(range.second));

  const std::string sig = num(s.ellipse_sigma);
  const std::string title = std::string("Error scatter and ") + sig + "-sigma ellipses per " + dimension_title(d) +
                            " (x error vs y error, mm)";
  SvgWriter svg(W, height, {{"class", "scatter"}, {"data-dimension", dimension_name(d)}});
  svg.text(W / 2, 22, title,
           {{"class", "title"}, {"text-anchor", "middle"}, {"font-size", "16"}, {"font-weight", "bold"}});
  legend(svg, report, 20, 48,
         {{sig + "-sigma covariance ellipse", ""}, {"mean +- " + sig + " std per axis (the paper's)", "6 4"}});
  for (std::size_t j = 0; j < bins.size(); ++j) {
    const double cx0 = 10.0 + cell_w * static_cast<double>(j % cols) + 80.0;
    const double cy0 = top + cell_h * static_cast<double>(j / cols) + 30.0;
    const LinearAxis xa(-lim, lim, cx0, cx0 + side);
    const LinearAxis ya(-lim, lim, cy0 + side, cy0);
    const double mm_px = side / (2.0 * lim);
    svg.open("g", {{"class", "panel"}, {"data-dimension", dimension_name(d)}, {"data-group", bins[j].second}});
    svg.text(cx0 + side / 2, cy0 - 10, bins[j].second, {{"text-anchor", "middle"}, {"font-weight", "bold"}});
    x_axis(svg, xa, cy0, cy0 + side, "x error (mm)");
    y_axis(svg, ya, cx0, cx0 + side, "y error (mm)");
    svg.element("rect", {{"x", px(cx0)},
                         {"y", px(cy0)},
                         {"width", px(side)},
                         {"height", px(side)},
                         {"fill", "none"},
                         {"stroke", "black"}});
    for (const auto& g : report.groups) {
      if (g.dimension != d || g.bin != bins[j].first) continue;
      const std::size_t k = run_index(report, g.run);
      const std::string c = colour(k);
      svg.open("g", {{"class", "series"},
                     {"data-run", g.run},
                     {"data-n", std::to_string(g.x.n)},
                     {"data-missing", std::to_string(g.x.missing)},
                     {"data-drawn", std::to_string(drawn[{g.run, g.bin}].size())},
                     {"fill", c},
                     {"fill-opacity", "0.45"}});
      for (const std::size_t i : drawn[{g.run, g.bin}]) {
        const double ex = *rows[i].error_x_mm, ey = *rows[i].error_y_mm;
        svg.element("circle", {{"class", "point"},
                               {"data-x-mm", num(ex)},
                               {"data-y-mm", num(ey)},
                               {"cx", px(xa.to_px(ex))},
                               {"cy", px(ya.to_px(ey))},
                               {"r", "1.8"}});
      }
      const ErrorEllipse& e = g.ellipse;
      if (e.defined()) {
        const std::string ecx = px(xa.to_px(e.mean_x)), ecy = px(ya.to_px(e.mean_y));
        // The y axis points up on screen: a counter-clockwise angle is a negative SVG rotation.
        svg.element("ellipse", {{"class", "cov-ellipse"},
                                {"data-run", g.run},
                                {"data-dimension", dimension_name(d)},
                                {"data-group", g.group},
                                {"data-n", std::to_string(e.n)},
                                {"data-mean-x-mm", num(e.mean_x)},
                                {"data-mean-y-mm", num(e.mean_y)},
                                {"data-semi-major-mm", num(e.semi_major)},
                                {"data-semi-minor-mm", num(e.semi_minor)},
                                {"data-angle-deg", num(e.major_angle_deg)},
                                {"data-sigma", sig},
                                {"cx", ecx},
                                {"cy", ecy},
                                {"rx", px(e.semi_major * mm_px)},
                                {"ry", px(e.semi_minor * mm_px)},
                                {"transform", "rotate(" + num(-e.major_angle_deg) + " " + ecx + " " + ecy + ")"},
                                {"fill", "none"},
                                {"stroke", c},
                                {"stroke-width", "2"}});
        svg.element("ellipse", {{"class", "aligned-ellipse"},
                                {"data-run", g.run},
                                {"data-dimension", dimension_name(d)},
                                {"data-group", g.group},
                                {"data-n", std::to_string(e.n)},
                                {"data-mean-x-mm", num(e.mean_x)},
                                {"data-mean-y-mm", num(e.mean_y)},
                                {"data-std-x-mm", num(e.std_x)},
                                {"data-std-y-mm", num(e.std_y)},
                                {"data-sigma", sig},
                                {"cx", ecx},
                                {"cy", ecy},
                                {"rx", px(e.aligned_semi_x * mm_px)},
                                {"ry", px(e.aligned_semi_y * mm_px)},
                                {"fill", "none"},
                                {"stroke", c},
                                {"stroke-width", "1.2"},
                                {"stroke-dasharray", "6 4"}});
        svg.element("path", {{"class", "centre"},
                             {"d", "M " + px(xa.to_px(e.mean_x) - 4) + " " + ecy + " h 8 M " + ecx + " " +
                                       px(ya.to_px(e.mean_y) - 4) + " v 8"},
                             {"stroke", c},
                             {"stroke-width", "2"}});
      }
      svg.close();
    }
    // Counts under the panel, per run.
    double tx = cx0;
    for (const auto& g : report.groups) {
      if (g.dimension != d || g.bin != bins[j].first) continue;
      const std::string t = "n=" + std::to_string(g.x.n) + (g.x.missing ? " m=" + std::to_string(g.x.missing) : "");
      svg.text(tx, cy0 + side + 46, t,
               {{"class", "count"}, {"font-size", "10"}, {"fill", colour(run_index(report, g.run))}});
      tx += 12 + 6.0 * static_cast<double>(t.size());
    }
    svg.close();
  }
  return svg.str();
}

std::string truth_svg(const Report& report, const std::vector<CheckRow>& rows, const ReportSettings& s) {
  if (report.truth_rows == 0) return "";
  const double W = static_cast<double>(s.figure_width_px), H = static_cast<double>(s.panel_height_px);
  const double cell_w = (W - 20.0) / 2.0;
  const double side = std::max(60.0, std::min(cell_w - 100.0, H + 60.0));
  const double top = 70.0, height = top + side + 90.0;
  std::vector<std::vector<std::size_t>> per_run(report.runs.size());
  std::vector<std::string> notes(report.runs.size());
  for (const auto& g : report.groups) {
    if (g.dimension != Dimension::all) continue;
    const std::size_t k = run_index(report, g.run);
    for (const std::size_t i : drawn_rows(g, rows, s.scatter_max_points)) {
      if (rows[i].has_truth()) per_run[k].push_back(i);
    }
    notes[k] = g.truth_n
                   ? " (median " + fmt("%.3f", g.median_abs_truth_diff_mm) + " mm, n=" + std::to_string(g.truth_n) + ")"
                   : " (no truth)";
  }
  double lo = 0.0, hi = 0.0;
  for (const auto& idx : per_run) {
    for (const std::size_t i : idx) {
      for (const double v :
           {*rows[i].error_x_mm, *rows[i].error_y_mm, *rows[i].truth_error_x_mm, *rows[i].truth_error_y_mm}) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  const auto range = nice_range(lo, hi, 5);
  const std::string title = "Camera-measured vs ground-truth error: median |measured - truth| = " +
                            fmt("%.3f", report.median_abs_truth_diff_mm) + " mm (" + std::to_string(report.truth_rows) +
                            " marks)";
  SvgWriter svg(W, height,
                {{"class", "truth"},
                 {"data-median-abs-diff-mm", num(report.median_abs_truth_diff_mm)},
                 {"data-max-abs-diff-mm", num(report.max_abs_truth_diff_mm)},
                 {"data-n", std::to_string(report.truth_rows)}});
  svg.text(W / 2, 22, title,
           {{"class", "title"}, {"text-anchor", "middle"}, {"font-size", "16"}, {"font-weight", "bold"}});
  legend(svg, report, 20, 48, {{"1:1 (measured = truth)", "4 3"}}, notes);
  for (int axis = 0; axis < 2; ++axis) {
    const double cx0 = 10.0 + cell_w * axis + 80.0, cy0 = top + 24.0;
    const LinearAxis xa(range.first, range.second, cx0, cx0 + side);
    const LinearAxis ya(range.first, range.second, cy0 + side, cy0);
    svg.open("g", {{"class", "panel"}, {"data-axis", kAxisNames[axis]}});
    svg.text(cx0 + side / 2, cy0 - 8, std::string(kAxisNames[axis]) + " error",
             {{"text-anchor", "middle"}, {"font-weight", "bold"}});
    x_axis(svg, xa, cy0, cy0 + side, std::string("ground-truth ") + kAxisNames[axis] + " error (mm)");
    y_axis(svg, ya, cx0, cx0 + side, std::string("camera-measured ") + kAxisNames[axis] + " error (mm)");
    svg.element("line", {{"class", "identity"},
                         {"x1", px(xa.to_px(range.first))},
                         {"y1", px(ya.to_px(range.first))},
                         {"x2", px(xa.to_px(range.second))},
                         {"y2", px(ya.to_px(range.second))},
                         {"stroke", "black"},
                         {"stroke-dasharray", "4 3"}});
    for (std::size_t k = 0; k < per_run.size(); ++k) {
      svg.open("g", {{"class", "series"}, {"data-run", report.runs[k]}, {"fill", colour(k)}, {"fill-opacity", "0.5"}});
      for (const std::size_t i : per_run[k]) {
        const double t = axis == 0 ? *rows[i].truth_error_x_mm : *rows[i].truth_error_y_mm;
        const double m = axis == 0 ? *rows[i].error_x_mm : *rows[i].error_y_mm;
        svg.element("circle", {{"class", "point"},
                               {"data-truth-mm", num(t)},
                               {"data-measured-mm", num(m)},
                               {"cx", px(xa.to_px(t))},
                               {"cy", px(ya.to_px(m))},
                               {"r", "2"}});
      }
      svg.close();
    }
    svg.close();
  }
  return svg.str();
}

std::vector<CheckPoint> check_points(const Report& report, const std::vector<CheckRow>& rows) {
  // (run index, check) -> the rows' totals; a check's rows share its stamp.
  std::map<std::pair<std::size_t, std::int64_t>, std::vector<std::size_t>> checks;
  for (std::size_t i = 0; i < rows.size(); ++i) checks[{run_index(report, rows[i].run), rows[i].check}].push_back(i);
  std::vector<CheckPoint> out;
  std::vector<std::int64_t> first(report.runs.size(), std::numeric_limits<std::int64_t>::max());
  for (const auto& [key, idx] : checks) first[key.first] = std::min(first[key.first], rows[idx.front()].stamp_ns);
  for (const auto& [key, idx] : checks) {
    CheckPoint p;
    p.run = report.runs[key.first];
    p.check = key.second;
    const CheckRow& r0 = rows[idx.front()];
    p.time_s = static_cast<double>(r0.stamp_ns - first[key.first]) * 1e-9;
    p.corrections_applied = r0.corrections_applied;
    p.correction_state = r0.correction_state;
    std::vector<double> t;
    for (const std::size_t i : idx) {
      if (rows[i].usable()) {
        t.push_back(*rows[i].error_mm);
      } else {
        ++p.missing;
      }
    }
    p.n = t.size();
    if (!t.empty()) {
      std::sort(t.begin(), t.end());
      p.median_mm = quantile_sorted(t, 0.5);
    }
    out.push_back(p);
  }
  std::stable_sort(out.begin(), out.end(), [&](const CheckPoint& a, const CheckPoint& b) {
    const std::size_t ra = run_index(report, a.run), rb = run_index(report, b.run);
    return ra != rb ? ra < rb : a.time_s < b.time_s;
  });
  return out;
}

std::string timeline_svg(const Report& report, const std::vector<CheckRow>& rows, const ReportSettings& s) {
  const std::vector<CheckPoint> points = check_points(report, rows);
  const double W = static_cast<double>(s.figure_width_px), H = static_cast<double>(s.panel_height_px) + 100.0;
  const double left = 80.0, right = W - 20.0, top = 70.0, bottom = H - 50.0;
  double t_hi = 0.0, e_hi = 0.0;
  for (const auto& p : points) {
    t_hi = std::max(t_hi, p.time_s);
    if (p.n > 0) e_hi = std::max(e_hi, p.median_mm);
  }
  const auto tr = nice_range(0.0, t_hi, 8);
  const auto er = nice_range(0.0, e_hi, 5);
  const LinearAxis xa(tr.first, tr.second, left, right);
  const LinearAxis ya(er.first, er.second, bottom, top);
  SvgWriter svg(W, H + 10.0, {{"class", "timeline"}});
  svg.text(W / 2, 22, "Median total error per check against time, per run",
           {{"class", "title"}, {"text-anchor", "middle"}, {"font-size", "16"}, {"font-weight", "bold"}});
  legend(svg, report, left, 48, {{"a correction applied", "2 2"}});
  svg.open("g", {{"class", "panel"}});
  x_axis(svg, xa, top, bottom, "time since the run's first check (s)", "s");
  y_axis(svg, ya, left, right, "median total error of the check (mm)");
  std::size_t begin = 0;
  while (begin < points.size()) {
    std::size_t end = begin;
    while (end < points.size() && points[end].run == points[begin].run) ++end;
    const std::size_t k = run_index(report, points[begin].run);
    const std::string c = colour(k);
    svg.open("g", {{"class", "series"}, {"data-run", points[begin].run}});
    // The trend line, broken at checks without a usable mark, under the points.
    std::vector<std::string> segments(1);
    for (std::size_t i = begin; i < end; ++i) {
      if (points[i].n == 0) {
        if (!segments.back().empty()) segments.emplace_back();
        continue;
      }
      segments.back() += (segments.back().empty() ? "" : " ") + px(xa.to_px(points[i].time_s)) + "," +
                         px(ya.to_px(points[i].median_mm));
    }
    for (const auto& seg : segments) {
      if (!seg.empty()) {
        svg.element("polyline",
                    {{"class", "trend"}, {"points", seg}, {"fill", "none"}, {"stroke", c}, {"stroke-width", "1.2"}});
      }
    }
    std::int64_t applied = points[begin].corrections_applied;
    for (std::size_t i = begin; i < end; ++i) {
      const CheckPoint& p = points[i];
      const double x = xa.to_px(p.time_s);
      if (p.corrections_applied > applied) {
        svg.element("line", {{"class", "correction-applied"},
                             {"data-run", p.run},
                             {"data-time-s", num(p.time_s)},
                             {"data-corrections", std::to_string(p.corrections_applied)},
                             {"x1", px(x)},
                             {"y1", px(top)},
                             {"x2", px(x)},
                             {"y2", px(bottom)},
                             {"stroke", c},
                             {"stroke-dasharray", "2 2"}});
      }
      applied = p.corrections_applied;
      if (p.n == 0) {
        // A check without a usable mark: a cross on the time axis, not a zero error.
        svg.element("path", {{"class", "check-missing"},
                             {"data-run", p.run},
                             {"data-check", std::to_string(p.check)},
                             {"data-time-s", num(p.time_s)},
                             {"data-missing", std::to_string(p.missing)},
                             {"d", "M " + px(x - 3) + " " + px(bottom - 3) + " l 6 6 M " + px(x + 3) + " " +
                                       px(bottom - 3) + " l -6 6"},
                             {"stroke", c}});
        continue;
      }
      const double y = ya.to_px(p.median_mm);
      svg.element("circle", {{"class", "check"},
                             {"data-run", p.run},
                             {"data-check", std::to_string(p.check)},
                             {"data-time-s", num(p.time_s)},
                             {"data-n", std::to_string(p.n)},
                             {"data-missing", std::to_string(p.missing)},
                             {"data-median-mm", num(p.median_mm)},
                             {"data-corrections", std::to_string(p.corrections_applied)},
                             {"data-correction-state", p.correction_state},
                             {"cx", px(x)},
                             {"cy", px(y)},
                             {"r", "2.5"},
                             {"fill", c}});
    }
    svg.close();
    begin = end;
  }
  svg.close();
  return svg.str();
}

std::vector<Figure> render_figures(const Report& report, const std::vector<CheckRow>& rows, const ReportSettings& s) {
  std::vector<Figure> out;
  if (rows.empty()) return out;
  const std::string sig = num(s.ellipse_sigma);
  const std::pair<Dimension, const char*> dims[] = {
      {Dimension::distance, "distance"}, {Dimension::angle, "angle"}, {Dimension::surface, "surface"}};
  if (s.box_plots) {
    const char* paper[] = {"the paper's Fig. 11 (experiment 3) and Fig. 15 (experiment 4)",
                           "the paper's Fig. 13 (experiment 3) and Fig. 15 (experiment 4)",
                           "per plane of experiment 4"};
    for (int i = 0; i < 3; ++i) {
      out.push_back({std::string("box_") + dims[i].second + ".svg", std::string("Box plots per ") + dims[i].second,
                     std::string("x, y and total error per ") + dims[i].second + " bin, runs side by side (" +
                         paper[i] + "). Box: quartiles; black line: median; whiskers: farthest samples within " +
                         num(s.whisker_iqr) +
                         " IQR of the quartiles; circles: outliers; under each box: usable / "
                         "missing marks.",
                     box_plot_svg(report, dims[i].first, s)});
    }
  }
  if (s.scatter_plots) {
    const char* paper[] = {"Fig. 12 bottom", "Fig. 14", "Fig. 16"};
    for (int i = 0; i < 3; ++i) {
      out.push_back(
          {std::string("scatter_") + dims[i].second + ".svg", std::string("Error ellipses per ") + dims[i].second,
           std::string("Each mark's (x, y) error; solid: the ") + sig + "-sigma covariance ellipse, dashed: mean +- " +
               sig + " std along x and y (the paper's " + paper[i] + ").",
           scatter_svg(report, rows, dims[i].first, s)});
    }
  }
  if (s.timeline_plots) {
    out.push_back({"timeline.svg", "Error per check against time",
                   "The median total error of each check's usable marks against the time since the run's first check, "
                   "one line per run; dashed verticals: a correction was applied (corrections_applied grew); crosses "
                   "on the axis: a check without a usable mark. Issue 14: with correction, median <= 1 mm within 3 s.",
                   timeline_svg(report, rows, s)});
  }
  if (s.truth_plots && report.truth_rows > 0) {
    out.push_back({"truth.svg", "Camera-measured vs ground truth",
                   "The camera-measured error against the simulator's ground-truth error of the same mark, x and y; "
                   "dashed: 1:1. Issue 14 asks for a median |measured - truth| of at most 0.3 mm.",
                   truth_svg(report, rows, s)});
  }
  return out;
}

}  // namespace mpar::projection_report
