// SPDX-License-Identifier: Apache-2.0
// index.html: well-formed XML (so a test can parse it), self-contained but for the SVG files it
// references in the same folder.
#include <cmath>
#include <cstdio>

#include "mpar/projection_report/figures.hpp"
#include "mpar/projection_report/svg.hpp"

namespace mpar::projection_report {

namespace {

std::string mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v == 0.0 ? 0.0 : v);
  return buf;
}

std::string truth3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::string td(const std::string& s, const std::string& cls = "") {
  return (cls.empty() ? "<td>" : "<td class=\"" + cls + "\">") + xml_escape(s) + "</td>";
}

std::string cell_or_dash(const AxisStatistics& a, double v) { return a.defined() ? mm(v) : "-"; }

std::string run_table(const Report& report, const std::string& run) {
  std::string out =
      "<table class=\"run\" data-run=\"" + xml_escape(run) +
      "\">\n<tr><th>group</th><th>rows</th><th>n</th><th>missing</th><th>median total (mm)</th><th>p95 total "
      "(mm)</th><th>max total (mm)</th><th>mean x (mm)</th><th>std x (mm)</th><th>mean y (mm)</th><th>std y "
      "(mm)</th><th>median |measured - truth| (mm)</th></tr>\n";
  for (const auto& g : report.groups) {
    if (g.run != run) continue;
    const std::string label =
        g.dimension == Dimension::all ? "all" : std::string(dimension_name(g.dimension)) + " " + g.group;
    out += "<tr data-dimension=\"" + std::string(dimension_name(g.dimension)) + "\" data-group=\"" +
           xml_escape(g.group) + "\">" + td(label) + td(std::to_string(g.rows)) + td(std::to_string(g.total.n)) +
           td(std::to_string(g.total.missing), g.total.missing ? "missing" : "") +
           td(cell_or_dash(g.total, g.total.median)) + td(cell_or_dash(g.total, g.total.p95)) +
           td(cell_or_dash(g.total, g.total.max)) + td(cell_or_dash(g.x, g.x.mean)) + td(cell_or_dash(g.x, g.x.std)) +
           td(cell_or_dash(g.y, g.y.mean)) + td(cell_or_dash(g.y, g.y.std)) +
           td(g.truth_n ? mm(g.median_abs_truth_diff_mm) : "-") + "</tr>\n";
  }
  return out + "</table>\n";
}

/// The run's group of `d` whose nominal is `nominal` (within half a bin), or null.
const GroupStatistics* near(const Report& report, const std::string& run, Dimension d, double nominal, double width) {
  for (const auto& g : report.groups) {
    if (g.run == run && g.dimension == d && std::abs(g.nominal - nominal) < 0.5 * width) return &g;
  }
  return nullptr;
}

std::string totals(const GroupStatistics* g) {
  if (g == nullptr) return "no data";
  if (!g->total.defined()) return "no usable mark (" + std::to_string(g->total.missing) + " missing)";
  return "median " + mm(g->total.median) + ", p95 " + mm(g->total.p95) + ", max " + mm(g->total.max) +
         " mm (n=" + std::to_string(g->total.n) + ", missing " + std::to_string(g->total.missing) + ")";
}

std::string bins_present(const Report& report, const std::string& run, Dimension d) {
  std::string out;
  for (const auto& g : report.groups) {
    if (g.run == run && g.dimension == d) out += (out.empty() ? "" : ", ") + g.group;
  }
  return out.empty() ? "none" : out;
}

}  // namespace

std::string index_html(const Report& report, const std::vector<Figure>& figures, const ReportSettings& s) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>MPAR projection check "
      "report</title>\n<style>\nbody{font-family:DejaVu Sans,Arial,sans-serif;margin:2em;max-width:1200px}\n"
      "table{border-collapse:collapse;margin:0.5em 0 1.5em 0}td,th{border:1px solid #bbb;padding:3px "
      "8px;text-align:right}th{background:#eee}td:first-child{text-align:left}\ntd.missing{color:#b00}\n"
      "figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{color:#444}\n"
      "</style>\n</head>\n<body>\n<h1>MPAR projection check report</h1>\n";
  h += "<p>" + std::to_string(report.rows) + " marks from " + std::to_string(report.sources.size()) + " CSV file(s), " +
       std::to_string(report.runs.size()) +
       " run(s). Errors are camera-measured minus planned, in the surface's x and y (mm); missing marks (outcome not "
       "ok/degraded) are counted as missing, never as zero error. Distance bins " +
       num(s.distance_bin_m) + " m, angle bins " + num(s.angle_bin_deg) + " deg (nominal = nearest multiple).</p>\n";
  if (report.rows_without_pose > 0) {
    h += "<p class=\"without-pose\" data-rows=\"" + std::to_string(report.rows_without_pose) + "\">" +
         std::to_string(report.rows_without_pose) +
         " mark(s) have no distance or angle (no tracked pose when they were written): they are in their run's "
         "totals and surface groups, in no distance or angle bin.</p>\n";
  }
  h += "<p>Sources:";
  for (const auto& src : report.sources) h += " <code>" + xml_escape(src) + "</code>";
  h += "</p>\n<p>Tables: <a href=\"summary.csv\">summary.csv</a> (statistics per run, group and axis), <a "
       "href=\"ellipses.csv\">ellipses.csv</a> (ellipses per run and group).</p>\n";

  for (const auto& run : report.runs) h += "<h2>Run " + xml_escape(run) + "</h2>\n" + run_table(report, run);

  h += "<h2>Paper vs ours</h2>\n<p>The paper's values as its text states them (Sec. 4.3, 4.4); ours per "
       "run.</p>\n<table class=\"paper\">\n<tr><th>quantity</th><th>paper (as stated)</th>";
  for (const auto& run : report.runs) h += "<th>ours: " + xml_escape(run) + "</th>";
  h += "<th>issue 14 target</th></tr>\n";
  auto row = [&](const std::string& what, const std::string& paper, auto ours, const std::string& target) {
    h += "<tr>" + td(what) + td(paper);
    for (const auto& run : report.runs) h += td(ours(run));
    h += td(target) + "</tr>\n";
  };
  row(
      "experiment 3, total error at 100 cm",
      "within 0.5 cm (the distance it was calibrated at; 90 and 110 cm also small)",
      [&](const std::string& run) { return totals(near(report, run, Dimension::distance, 1.0, s.distance_bin_m)); },
      "true calibration and given + correction: median <= 1 mm");
  row(
      "overall", "centimeter-level accuracy from different distances and angles (abstract, Sec. 5)",
      [&](const std::string& run) { return totals(report.find(run, Dimension::all, "all")); }, "");
  row(
      "distances", "experiment 3: 90, 100, 110, 120, 130, 140 cm; experiment 4: 90, 100, 110 cm",
      [&](const std::string& run) { return bins_present(report, run, Dimension::distance); }, "");
  row(
      "angles", "experiment 3: five angles (left negative, right positive); experiment 4: -30, 0, +30 deg",
      [&](const std::string& run) { return bins_present(report, run, Dimension::angle); }, "");
  row(
      "x against y", "experiment 3: the error along y is larger than along x",
      [&](const std::string& run) {
        const GroupStatistics* g = report.find(run, Dimension::all, "all");
        if (g == nullptr || !g->x.defined()) return std::string("no data");
        return "std x " + mm(g->x.std) + ", std y " + mm(g->y.std) + " mm";
      },
      "");
  row(
      "bias (ellipse centre)", "experiment 4: centre around the origin, bias close to 0; random errors dominate",
      [&](const std::string& run) {
        const GroupStatistics* g = report.find(run, Dimension::all, "all");
        if (g == nullptr || !g->x.defined()) return std::string("no data");
        return "mean x " + mm(g->x.mean) + ", mean y " + mm(g->y.mean) + " mm";
      },
      "");
  row(
      "angle sensitivity", "experiment 3: not sensitive to the projection angle",
      [&](const std::string& run) {
        double lo = 1e300, hi = -1e300;
        int k = 0;
        for (const auto& g : report.groups) {
          if (g.run != run || g.dimension != Dimension::angle || !g.total.defined()) continue;
          lo = std::min(lo, g.total.median);
          hi = std::max(hi, g.total.median);
          ++k;
        }
        if (k == 0) return std::string("no data");
        return "median total " + mm(lo) + " .. " + mm(hi) + " mm over " + std::to_string(k) + " angle bin(s)";
      },
      "");
  row(
      "camera-measured vs ground truth", "(no ground truth in the paper)",
      [&](const std::string& run) {
        const GroupStatistics* g = report.find(run, Dimension::all, "all");
        if (g == nullptr || g->truth_n == 0) return std::string("no truth");
        return "median |measured - truth| " + truth3(g->median_abs_truth_diff_mm) +
               " mm (n=" + std::to_string(g->truth_n) + ")";
      },
      "median <= 0.3 mm");
  h += "</table>\n";

  h += "<h2>Figures</h2>\n";
  if (figures.empty()) h += "<p>No figures: the CSVs hold no rows.</p>\n";
  for (const auto& f : figures) {
    h += "<figure>\n<img src=\"" + xml_escape(f.file) + "\" alt=\"" + xml_escape(f.title) + "\"/>\n<figcaption><b>" +
         xml_escape(f.title) + ".</b> " + xml_escape(f.caption) + "</figcaption>\n</figure>\n";
  }
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace mpar::projection_report
