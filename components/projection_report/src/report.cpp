// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "mpar/projection_report/figures.hpp"
#include "mpar/projection_report/svg.hpp"

namespace mpar::projection_report {

const char* dimension_name(Dimension d) {
  switch (d) {
    case Dimension::all: return "all";
    case Dimension::distance: return "distance";
    case Dimension::angle: return "angle";
    case Dimension::surface: return "surface";
  }
  return "?";
}

const GroupStatistics* Report::find(const std::string& run, Dimension d, const std::string& group) const {
  for (const auto& g : groups) {
    if (g.run == run && g.dimension == d && g.group == group) return &g;
  }
  return nullptr;
}

std::int64_t bin_index(double value, double width) { return static_cast<std::int64_t>(std::llround(value / width)); }

namespace {

// Decimals that print every multiple of `width` exactly (0.1 -> 1, 0.25 -> 2, 10 -> 0).
int decimals_of(double width) {
  for (int d = 0; d < 6; ++d) {
    const double scaled = width * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 6;
}

}  // namespace

std::string bin_label(Dimension d, std::int64_t bin, double width) {
  char buf[64];
  const double nominal = static_cast<double>(bin) * width + 0.0;
  std::snprintf(buf, sizeof buf, "%.*f %s", decimals_of(width), nominal == 0.0 ? 0.0 : nominal,
                d == Dimension::distance ? "m" : "deg");
  return buf;
}

namespace {

void fill_statistics(GroupStatistics& g, const std::vector<CheckRow>& rows, const ReportSettings& s) {
  std::vector<double> x, y, t, diff;
  std::size_t missing = 0;
  for (const std::size_t i : g.row_indices) {
    const CheckRow& r = rows[i];
    if (!r.usable()) {
      ++missing;
      continue;
    }
    x.push_back(*r.error_x_mm);
    y.push_back(*r.error_y_mm);
    t.push_back(*r.error_mm);
    if (r.has_truth())
      diff.push_back(std::hypot(*r.error_x_mm - *r.truth_error_x_mm, *r.error_y_mm - *r.truth_error_y_mm));
  }
  g.rows = g.row_indices.size();
  g.ellipse = error_ellipse(x, y, s.ellipse_sigma);
  g.x = axis_statistics(std::move(x), missing, s.whisker_iqr);
  g.y = axis_statistics(std::move(y), missing, s.whisker_iqr);
  g.total = axis_statistics(std::move(t), missing, s.whisker_iqr);
  g.truth_n = diff.size();
  if (!diff.empty()) {
    std::sort(diff.begin(), diff.end());
    g.median_abs_truth_diff_mm = quantile_sorted(diff, 0.5);
    g.max_abs_truth_diff_mm = diff.back();
  }
}

}  // namespace

Report build_report(const std::vector<CheckRow>& rows, const ReportSettings& s) {
  s.validate();
  Report report;
  report.rows = rows.size();
  std::vector<std::string> surfaces;
  std::map<std::string, std::size_t> run_index;
  for (const auto& r : rows) {
    if (run_index.emplace(r.run, report.runs.size()).second) report.runs.push_back(r.run);
    if (std::find(surfaces.begin(), surfaces.end(), r.surface) == surfaces.end()) surfaces.push_back(r.surface);
    if (std::find(report.sources.begin(), report.sources.end(), r.source) == report.sources.end()) {
      report.sources.push_back(r.source);
    }
  }
  std::vector<double> diff;
  for (const auto& r : rows) {
    if (r.usable() && r.has_truth()) {
      diff.push_back(std::hypot(*r.error_x_mm - *r.truth_error_x_mm, *r.error_y_mm - *r.truth_error_y_mm));
    }
  }
  report.truth_rows = diff.size();
  if (!diff.empty()) {
    std::sort(diff.begin(), diff.end());
    report.median_abs_truth_diff_mm = quantile_sorted(diff, 0.5);
    report.max_abs_truth_diff_mm = diff.back();
  }
  struct PerRun {
    std::vector<std::size_t> all;
    std::map<std::int64_t, std::vector<std::size_t>> distance, angle, surface;
  };
  std::vector<PerRun> per_run(report.runs.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const CheckRow& r = rows[i];
    PerRun& p = per_run[run_index[r.run]];
    p.all.push_back(i);
    if (r.distance_m) p.distance[bin_index(*r.distance_m, s.distance_bin_m)].push_back(i);
    if (r.angle_deg) p.angle[bin_index(*r.angle_deg, s.angle_bin_deg)].push_back(i);
    if (!r.distance_m || !r.angle_deg) ++report.rows_without_pose;
    p.surface[static_cast<std::int64_t>(std::find(surfaces.begin(), surfaces.end(), r.surface) - surfaces.begin())]
        .push_back(i);
  }
  for (std::size_t k = 0; k < report.runs.size(); ++k) {
    auto add = [&](Dimension d, std::int64_t bin, std::string label, double nominal, std::vector<std::size_t> idx) {
      GroupStatistics g;
      g.run = report.runs[k];
      g.dimension = d;
      g.group = std::move(label);
      g.bin = bin;
      g.nominal = nominal;
      g.row_indices = std::move(idx);
      fill_statistics(g, rows, s);
      report.groups.push_back(std::move(g));
    };
    add(Dimension::all, 0, "all", 0.0, per_run[k].all);
    for (auto& [bin, idx] : per_run[k].distance) {
      add(Dimension::distance, bin, bin_label(Dimension::distance, bin, s.distance_bin_m),
          static_cast<double>(bin) * s.distance_bin_m, idx);
    }
    for (auto& [bin, idx] : per_run[k].angle) {
      add(Dimension::angle, bin, bin_label(Dimension::angle, bin, s.angle_bin_deg),
          static_cast<double>(bin) * s.angle_bin_deg + 0.0, idx);
    }
    for (auto& [bin, idx] : per_run[k].surface) {
      add(Dimension::surface, bin, surfaces[static_cast<std::size_t>(bin)], 0.0, idx);
    }
  }
  return report;
}

std::string summary_csv(const Report& report) {
  std::string out =
      "run,dimension,group,nominal,axis,n,missing,median_mm,q1_mm,q3_mm,whisker_low_mm,whisker_high_mm,outliers,"
      "mean_mm,std_mm,p95_mm,min_mm,max_mm\n";
  for (const auto& g : report.groups) {
    const std::pair<const char*, const AxisStatistics*> axes[] = {{"x", &g.x}, {"y", &g.y}, {"total", &g.total}};
    for (const auto& [name, a] : axes) {
      out += csv_quote(g.run) + "," + dimension_name(g.dimension) + "," + csv_quote(g.group) + "," + num(g.nominal) +
             "," + name + "," + std::to_string(a->n) + "," + std::to_string(a->missing);
      if (a->defined()) {
        for (const double v : {a->median, a->q1, a->q3, a->whisker_low, a->whisker_high}) out += "," + num(v);
        out += "," + std::to_string(a->outliers.size());
        for (const double v : {a->mean, a->std, a->p95, a->min, a->max}) out += "," + num(v);
      } else {
        out += ",,,,,,0,,,,,";  // no usable mark: no statistic, never a zero
      }
      out += "\n";
    }
  }
  return out;
}

std::string ellipses_csv(const Report& report) {
  std::string out =
      "run,dimension,group,n,missing,sigma,mean_x_mm,mean_y_mm,std_x_mm,std_y_mm,cov_xy_mm2,aligned_semi_x_mm,"
      "aligned_semi_y_mm,semi_major_mm,semi_minor_mm,major_angle_deg,truth_n,median_abs_truth_diff_mm\n";
  for (const auto& g : report.groups) {
    const ErrorEllipse& e = g.ellipse;
    out += csv_quote(g.run) + "," + dimension_name(g.dimension) + "," + csv_quote(g.group) + "," + std::to_string(e.n) +
           "," + std::to_string(g.x.missing) + "," + num(e.sigma);
    if (e.defined()) {
      for (const double v : {e.mean_x, e.mean_y, e.std_x, e.std_y, e.cov_xy, e.aligned_semi_x, e.aligned_semi_y,
                             e.semi_major, e.semi_minor, e.major_angle_deg}) {
        out += "," + num(v);
      }
    } else {
      out += ",,,,,,,,,,";
    }
    out += "," + std::to_string(g.truth_n) + "," + (g.truth_n > 0 ? num(g.median_abs_truth_diff_mm) : std::string());
    out += "\n";
  }
  return out;
}

namespace {

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("projection report: cannot write " + path.string());
  out << text;
  out.close();
  if (!out) throw std::runtime_error("projection report: error writing " + path.string());
}

}  // namespace

ReportFiles write_report(const Report& report, const std::vector<CheckRow>& rows, const ReportSettings& s,
                         const std::string& out_dir) {
  s.validate();
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("projection report: cannot create " + out_dir + ": " + ec.message());
  const std::filesystem::path dir(out_dir);
  ReportFiles files;
  const std::vector<Figure> figures = render_figures(report, rows, s);
  for (const auto& fig : figures) {
    write_file(dir / fig.file, fig.svg);
    files.figures.push_back(fig.file);
  }
  write_file(dir / "summary.csv", summary_csv(report));
  write_file(dir / "ellipses.csv", ellipses_csv(report));
  files.tables = {"summary.csv", "ellipses.csv"};
  write_file(dir / files.index, index_html(report, figures, s));
  return files;
}

}  // namespace mpar::projection_report
