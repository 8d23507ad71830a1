// SPDX-License-Identifier: Apache-2.0
// The report end to end on a hand-made CSV: the groups' statistics equal the test's own
// recomputation, every figure is written and well-formed, the numbers the figures carry are those
// statistics, the drawn geometry maps back through the axes to them, missing marks are counted
// (never zero), and the command writes the folder or refuses with its exit code.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "mpar/projection_report/figures.hpp"
#include "mpar/projection_report/report.hpp"
#include "report_test_data.hpp"
#include "xml_lite.hpp"

namespace mpar::projection_report {
namespace {

using testing::Mark;
using testing::ref_quantile;
using testing::XmlElement;

/// Two runs over the experiment-4 grid (90/100/110 cm x -30/0/+30 deg) on two surfaces, with
/// jittered poses, every 7th mark missing; run "true" has ground truth; run "given" has an extra
/// bin (1.3 m) whose marks are all washed out.
std::vector<Mark> hand_made_marks() {
  std::vector<Mark> marks;
  std::mt19937 rng(14);
  std::normal_distribution<double> noise(0.0, 1.0);
  int k = 0;
  for (const std::string run : {"true", "given"}) {
    const double bias = run == "true" ? 0.2 : 3.0;
    int check = 0;
    for (const double d : {0.9, 1.0, 1.1}) {
      for (const double a : {-30.0, 0.0, 30.0}) {
        for (const std::string surface : {"wall", "floor"}) {
          const double jd = (check % 3 - 1) * 0.02, ja = (check % 2 ? 2.0 : -2.0);
          for (int m = 0; m < 6; ++m, ++k) {
            Mark mk;
            mk.run = run;
            mk.check = check;
            mk.surface = surface;
            mk.distance_m = d + jd;
            mk.angle_deg = a + ja;
            mk.mark = m;
            if (run == "given") {  // a correction accepted at the seventh check
              mk.correction_state = check >= 6 ? "accepted" : "collecting";
              mk.corrections_applied = check >= 6 ? 1 : 0;
            }
            if (k % 7 == 3) {
              mk.outcome = "insufficient_data";
              mk.reason = "not found";
              marks.push_back(mk);
              continue;
            }
            mk.outcome = k % 11 == 5 ? "degraded" : "ok";
            if (mk.outcome == "degraded") mk.reason = "contrast 7.1, near the gate";
            mk.error_x_mm = bias + 0.5 * noise(rng) + (d - 1.0) * 10.0;
            mk.error_y_mm = -bias + 0.8 * noise(rng);
            if (run == "true") {
              mk.truth_x_mm = mk.error_x_mm - 0.1 * noise(rng);
              mk.truth_y_mm = mk.error_y_mm - 0.1 * noise(rng);
            }
            marks.push_back(mk);
          }
          ++check;
        }
      }
    }
    if (run == "given") {
      for (int m = 0; m < 3; ++m) {
        Mark mk;
        mk.run = run;
        mk.check = check;
        mk.distance_m = 1.3;
        mk.mark = m;
        mk.outcome = "quality_gate";
        mk.reason = "washed out, 12% clipped";
        mk.correction_state = "accepted";
        mk.corrections_applied = 1;
        marks.push_back(mk);
      }
    }
  }
  return marks;
}

/// The test's own grouping: label of a mark in a dimension, as the README defines the bins.
std::string label_of(const Mark& m, Dimension d) {
  char buf[32];
  switch (d) {
    case Dimension::all: return "all";
    case Dimension::distance:
      std::snprintf(buf, sizeof buf, "%.1f m", std::round(m.distance_m / 0.1) * 0.1);
      return buf;
    case Dimension::angle:
      std::snprintf(buf, sizeof buf, "%.0f deg", std::round(m.angle_deg / 10.0) * 10.0 + 0.0);
      return buf;
    case Dimension::surface: return m.surface;
  }
  return "";
}

struct Expected {
  std::vector<double> x, y, t, diff;
  std::size_t missing = 0;
};

std::map<std::tuple<std::string, Dimension, std::string>, Expected> recompute(const std::vector<Mark>& marks) {
  std::map<std::tuple<std::string, Dimension, std::string>, Expected> out;
  for (const auto& m : marks) {
    for (const Dimension d : {Dimension::all, Dimension::distance, Dimension::angle, Dimension::surface}) {
      Expected& e = out[{m.run, d, label_of(m, d)}];
      if (m.outcome != "ok" && m.outcome != "degraded") {
        ++e.missing;
        continue;
      }
      e.x.push_back(m.error_x_mm);
      e.y.push_back(m.error_y_mm);
      e.t.push_back(std::hypot(m.error_x_mm, m.error_y_mm));
      if (m.truth_x_mm) e.diff.push_back(std::hypot(m.error_x_mm - *m.truth_x_mm, m.error_y_mm - *m.truth_y_mm));
    }
  }
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}
double sample_std(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.size() > 1 ? std::sqrt(s / (v.size() - 1)) : 0.0;
}

const std::vector<double>& axis_values(const Expected& e, const std::string& axis) {
  return axis == "x" ? e.x : axis == "y" ? e.y : e.t;
}

Dimension dimension_of(const std::string& name) {
  if (name == "distance") return Dimension::distance;
  if (name == "angle") return Dimension::angle;
  if (name == "surface") return Dimension::surface;
  return Dimension::all;
}

// CSV values are written with 9 significant digits.
constexpr double kCsvTol = 1e-6;

class ReportFigures : public ::testing::Test {
 protected:
  void SetUp() override {
    marks_ = hand_made_marks();
    rows_ = parse_check_csv(testing::csv(marks_), "hand.csv");
    report_ = build_report(rows_, settings_);
    dir_ = testing::temp_dir("report");
    files_ = write_report(report_, rows_, settings_, dir_);
    expected_ = recompute(marks_);
  }
  XmlElement load(const std::string& file) const { return testing::parse_xml(testing::slurp(dir_ + "/" + file)); }

  ReportSettings settings_;
  std::vector<Mark> marks_;
  std::vector<CheckRow> rows_;
  Report report_;
  std::string dir_;
  ReportFiles files_;
  std::map<std::tuple<std::string, Dimension, std::string>, Expected> expected_;
};

TEST_F(ReportFigures, GroupStatisticsEqualTheTestsOwnRecomputation) {
  ASSERT_EQ(report_.runs, (std::vector<std::string>{"true", "given"}));
  // Per run: all + 3 distances (+ 1.3 m for given) + 3 angles + 2 surfaces.
  EXPECT_EQ(report_.groups.size(), 9u + 10u);
  EXPECT_EQ(report_.groups.size(), expected_.size());
  for (const auto& g : report_.groups) {
    SCOPED_TRACE(g.run + " " + dimension_name(g.dimension) + " " + g.group);
    const auto it = expected_.find({g.run, g.dimension, g.group});
    ASSERT_NE(it, expected_.end());
    const Expected& e = it->second;
    EXPECT_EQ(g.rows, e.x.size() + e.missing);
    EXPECT_EQ(g.total.missing, e.missing);
    EXPECT_EQ(g.x.n, e.x.size());
    if (e.x.empty()) continue;
    EXPECT_NEAR(g.x.median, ref_quantile(e.x, 0.5), kCsvTol);
    EXPECT_NEAR(g.y.q1, ref_quantile(e.y, 0.25), kCsvTol);
    EXPECT_NEAR(g.total.q3, ref_quantile(e.t, 0.75), kCsvTol);
    EXPECT_NEAR(g.total.p95, ref_quantile(e.t, 0.95), kCsvTol);
    EXPECT_NEAR(g.x.mean, mean(e.x), kCsvTol);
    EXPECT_NEAR(g.y.std, sample_std(e.y), kCsvTol);
    EXPECT_NEAR(g.ellipse.std_x, sample_std(e.x), kCsvTol);
    EXPECT_EQ(g.truth_n, e.diff.size());
    if (!e.diff.empty()) {
      EXPECT_NEAR(g.median_abs_truth_diff_mm, ref_quantile(e.diff, 0.5), kCsvTol);
    }
  }
  // The grid's distances and angles, binned to the nearest 0.1 m / 10 deg despite the jitter.
  EXPECT_NE(report_.find("true", Dimension::distance, "0.9 m"), nullptr);
  EXPECT_NE(report_.find("true", Dimension::angle, "-30 deg"), nullptr);
  EXPECT_EQ(report_.find("true", Dimension::distance, "1.3 m"), nullptr);
}

TEST_F(ReportFigures, MissingMarksAreCountedNeverZero) {
  const GroupStatistics* g = report_.find("given", Dimension::distance, "1.3 m");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->rows, 3u);
  EXPECT_EQ(g->total.n, 0u);
  EXPECT_EQ(g->total.missing, 3u);
  EXPECT_FALSE(g->total.defined());
  // The run's totals exclude them: its median is that of the usable marks only.
  const auto& all = expected_.at({"given", Dimension::all, "all"});
  const GroupStatistics* ga = report_.find("given", Dimension::all, "all");
  EXPECT_EQ(ga->total.missing, all.missing);
  EXPECT_GT(all.missing, 3u);
  EXPECT_NEAR(ga->total.median, ref_quantile(all.t, 0.5), kCsvTol);
  // summary.csv: counts and empty statistics, not zeros.
  const std::string summary = testing::slurp(dir_ + "/summary.csv");
  EXPECT_NE(summary.find("given,distance,1.3 m,1.3,total,0,3,,,,,,0,,,,,\n"), std::string::npos);
  // The box plot shows the group with n = 0 and no median.
  const XmlElement svg = load("box_distance.svg");
  int seen = 0;
  for (const XmlElement* box : svg.find_all("g", "box")) {
    if (box->at("data-group") != "1.3 m") continue;
    ++seen;
    EXPECT_EQ(box->at("data-n"), "0");
    EXPECT_EQ(box->at("data-missing"), "3");
    EXPECT_FALSE(box->has("data-median-mm"));
    EXPECT_TRUE(box->find_all("line", "median").empty());
  }
  EXPECT_EQ(seen, 3);  // x, y, total
}

TEST_F(ReportFigures, EveryFigureIsWrittenAndWellFormed) {
  const std::set<std::string> want = {"box_distance.svg",     "box_angle.svg",     "box_surface.svg",
                                      "scatter_distance.svg", "scatter_angle.svg", "scatter_surface.svg",
                                      "timeline.svg",         "truth.svg"};
  EXPECT_EQ(std::set<std::string>(files_.figures.begin(), files_.figures.end()), want);
  for (const auto& f : files_.figures) {
    SCOPED_TRACE(f);
    XmlElement svg;
    ASSERT_NO_THROW(svg = load(f));
    EXPECT_EQ(svg.name, "svg");
    EXPECT_EQ(svg.at("xmlns"), "http://www.w3.org/2000/svg");
    const auto titles = svg.find_all("text", "title");
    ASSERT_EQ(titles.size(), 1u);
    EXPECT_FALSE(titles[0]->text.empty());
    // A legend entry per run, and axis labels with units.
    std::set<std::string> legend_runs;
    for (const XmlElement* item : svg.find_all("g", "legend-item")) {
      if (item->has("data-run")) legend_runs.insert(item->at("data-run"));
    }
    EXPECT_EQ(legend_runs, (std::set<std::string>{"true", "given"}));
    const auto labels = svg.find_all("text", "axis-label");
    ASSERT_FALSE(labels.empty());
    bool has_mm = false;
    for (const XmlElement* l : labels) has_mm |= l->text.find("(mm)") != std::string::npos;
    EXPECT_TRUE(has_mm);
    EXPECT_FALSE(svg.find_all("g", "tick").empty());
  }
  for (const auto& t : files_.tables) EXPECT_TRUE(std::filesystem::exists(dir_ + "/" + t)) << t;
}

TEST_F(ReportFigures, BoxesCarryTheStatisticsAndAreDrawnToTheAxisScale) {
  int boxes = 0;
  for (const std::string file : {"box_distance.svg", "box_angle.svg", "box_surface.svg"}) {
    SCOPED_TRACE(file);
    const XmlElement svg = load(file);
    for (const XmlElement* panel : svg.find_all("g", "panel")) {
      const auto axes = panel->find_all("g", "axis");
      const XmlElement* y = nullptr;
      for (const XmlElement* a : axes) {
        if (a->at("data-axis") == "y") y = a;
      }
      ASSERT_NE(y, nullptr);
      const double v0 = y->number("data-value-lo"), v1 = y->number("data-value-hi");
      const double p0 = y->number("data-px-lo"), p1 = y->number("data-px-hi");
      const auto value_at = [&](double pixel) { return v0 + (pixel - p0) / (p1 - p0) * (v1 - v0); };
      // Pixels are written with 2 decimals: half a hundredth of a pixel in value, plus slack.
      const double px_tol = 0.006 * std::abs((v1 - v0) / (p1 - p0));
      for (const XmlElement* tick : y->find_all("g", "tick")) {
        const XmlElement& line = *tick->find_all("line")[0];
        EXPECT_NEAR(value_at(line.number("y1")), tick->number("data-value"), px_tol);
      }
      for (const XmlElement* box : panel->find_all("g", "box")) {
        const std::string axis = box->at("data-axis");
        EXPECT_EQ(axis, panel->at("data-axis"));
        const Expected& e =
            expected_.at({box->at("data-run"), dimension_of(box->at("data-dimension")), box->at("data-group")});
        const auto& v = axis_values(e, axis);
        EXPECT_EQ(box->number("data-n"), static_cast<double>(v.size()));
        EXPECT_EQ(box->number("data-missing"), static_cast<double>(e.missing));
        if (v.empty()) continue;
        ++boxes;
        const double median = ref_quantile(v, 0.5), q1 = ref_quantile(v, 0.25), q3 = ref_quantile(v, 0.75);
        EXPECT_NEAR(box->number("data-median-mm"), median, kCsvTol);
        EXPECT_NEAR(box->number("data-q1-mm"), q1, kCsvTol);
        EXPECT_NEAR(box->number("data-q3-mm"), q3, kCsvTol);
        EXPECT_NEAR(box->number("data-mean-mm"), mean(v), kCsvTol);
        // Tukey whiskers recomputed: the farthest samples within 1.5 IQR.
        double wl = q1, wh = q3;
        std::size_t outliers = 0;
        for (double s : v) {
          if (s >= q1 - 1.5 * (q3 - q1) && s <= q3 + 1.5 * (q3 - q1)) {
            wl = std::min(wl, s);
            wh = std::max(wh, s);
          } else {
            ++outliers;
          }
        }
        EXPECT_NEAR(box->number("data-whisker-low-mm"), wl, kCsvTol);
        EXPECT_NEAR(box->number("data-whisker-high-mm"), wh, kCsvTol);
        EXPECT_EQ(box->number("data-outliers"), static_cast<double>(outliers));
        EXPECT_EQ(box->find_all("circle", "outlier").size(), outliers);
        // The geometry: the median line's y maps back through the axis to the median, the box
        // spans q1..q3, the whiskers end at their values.
        const auto med = box->find_all("line", "median");
        ASSERT_EQ(med.size(), 1u);
        EXPECT_NEAR(value_at(med[0]->number("y1")), median, px_tol);
        const XmlElement& rect = *box->find_all("rect", "iqr").at(0);
        EXPECT_NEAR(value_at(rect.number("y")), q3, px_tol);
        if (rect.number("height") > 0.5) {
          EXPECT_NEAR(value_at(rect.number("y") + rect.number("height")), q1, 2 * px_tol);
        }
        const auto whiskers = box->find_all("line", "whisker");
        ASSERT_EQ(whiskers.size(), 2u);
        EXPECT_NEAR(value_at(whiskers[0]->number("y2")), wh, px_tol);
        EXPECT_NEAR(value_at(whiskers[1]->number("y2")), wl, px_tol);
        // Inside the plotted range.
        EXPECT_GE(median, std::min(v0, v1));
        EXPECT_LE(median, std::max(v0, v1));
      }
    }
  }
  // 19 groups minus the 3 "all" ones... all groups but "all" appear: (9 + 10 - 2 - 1 empty) x 3 axes.
  EXPECT_EQ(boxes, (19 - 2 - 1) * 3);
}

TEST_F(ReportFigures, EllipsesCarryTheStatisticsAndAreDrawnToTheAxisScale) {
  int ellipses = 0;
  for (const std::string file : {"scatter_distance.svg", "scatter_angle.svg", "scatter_surface.svg"}) {
    SCOPED_TRACE(file);
    const XmlElement svg = load(file);
    for (const XmlElement* panel : svg.find_all("g", "panel")) {
      const XmlElement *xa = nullptr, *ya = nullptr;
      for (const XmlElement* a : panel->find_all("g", "axis")) (a->at("data-axis") == "x" ? xa : ya) = a;
      ASSERT_TRUE(xa && ya);
      const auto map = [](const XmlElement* a, double pixel) {
        return a->number("data-value-lo") + (pixel - a->number("data-px-lo")) /
                                                (a->number("data-px-hi") - a->number("data-px-lo")) *
                                                (a->number("data-value-hi") - a->number("data-value-lo"));
      };
      const double px_per_mm = std::abs((xa->number("data-px-hi") - xa->number("data-px-lo")) /
                                        (xa->number("data-value-hi") - xa->number("data-value-lo")));
      // Equal scales in x and y: a circle of errors looks like a circle.
      EXPECT_NEAR(px_per_mm,
                  std::abs((ya->number("data-px-hi") - ya->number("data-px-lo")) /
                           (ya->number("data-value-hi") - ya->number("data-value-lo"))),
                  1e-9);
      const double tol = 0.006 / px_per_mm;
      for (const XmlElement* el : panel->find_all("ellipse", "cov-ellipse")) {
        ++ellipses;
        const Expected& e =
            expected_.at({el->at("data-run"), dimension_of(el->at("data-dimension")), el->at("data-group")});
        EXPECT_EQ(el->number("data-n"), static_cast<double>(e.x.size()));
        EXPECT_NEAR(el->number("data-mean-x-mm"), mean(e.x), kCsvTol);
        EXPECT_NEAR(el->number("data-mean-y-mm"), mean(e.y), kCsvTol);
        // Covariance recomputed; the 2-sigma semi-axes checked through the trace and determinant
        // (a^2 + b^2 = 4 (var x + var y), a b = 4 sqrt(det)), not through the library's formula.
        const double mx = mean(e.x), my = mean(e.y);
        double sxx = 0, syy = 0, sxy = 0;
        for (std::size_t i = 0; i < e.x.size(); ++i) {
          sxx += (e.x[i] - mx) * (e.x[i] - mx);
          syy += (e.y[i] - my) * (e.y[i] - my);
          sxy += (e.x[i] - mx) * (e.y[i] - my);
        }
        const double nm1 = e.x.size() - 1.0;
        sxx /= nm1, syy /= nm1, sxy /= nm1;
        const double a = el->number("data-semi-major-mm"), b = el->number("data-semi-minor-mm");
        EXPECT_NEAR(a * a + b * b, 4.0 * (sxx + syy), 1e-5);
        EXPECT_NEAR(a * b, 4.0 * std::sqrt(sxx * syy - sxy * sxy), 1e-5);
        // The major axis direction is an eigenvector: (C - lambda I) v = 0.
        const double th = el->number("data-angle-deg") * M_PI / 180.0, lambda = a * a / 4.0;
        EXPECT_NEAR((sxx - lambda) * std::cos(th) + sxy * std::sin(th), 0.0, 1e-5);
        // Drawn: the centre maps back to the mean, the radii are the semi-axes at the axis scale.
        EXPECT_NEAR(map(xa, el->number("cx")), mx, tol);
        EXPECT_NEAR(map(ya, el->number("cy")), my, tol);
        EXPECT_NEAR(el->number("rx") / px_per_mm, a, 2 * tol);
        EXPECT_NEAR(el->number("ry") / px_per_mm, b, 2 * tol);
      }
      for (const XmlElement* el : panel->find_all("ellipse", "aligned-ellipse")) {
        const Expected& e =
            expected_.at({el->at("data-run"), dimension_of(el->at("data-dimension")), el->at("data-group")});
        EXPECT_NEAR(el->number("data-std-x-mm"), sample_std(e.x), kCsvTol);
        EXPECT_NEAR(el->number("data-std-y-mm"), sample_std(e.y), kCsvTol);
        EXPECT_NEAR(el->number("rx") / px_per_mm, 2.0 * sample_std(e.x), 2 * tol);  // the paper's mean +- 2 std
        EXPECT_NEAR(el->number("ry") / px_per_mm, 2.0 * sample_std(e.y), 2 * tol);
      }
      // Every usable mark of the panel is drawn once (below the point cap), at its errors.
      for (const XmlElement* series : panel->find_all("g", "series")) {
        const Expected& e =
            expected_.at({series->at("data-run"), dimension_of(panel->at("data-dimension")), panel->at("data-group")});
        const auto points = series->find_all("circle", "point");
        ASSERT_EQ(points.size(), e.x.size());
        std::multiset<long long> want, got;
        for (double v : e.x) want.insert(std::llround(v * 1e5));
        for (const XmlElement* p : points) {
          got.insert(std::llround(p->number("data-x-mm") * 1e5));
          EXPECT_NEAR(map(xa, p->number("cx")), p->number("data-x-mm"), tol);
          EXPECT_NEAR(map(ya, p->number("cy")), p->number("data-y-mm"), tol);
        }
        EXPECT_EQ(got, want);
      }
    }
  }
  EXPECT_EQ(ellipses, 19 - 2 - 1);
}

TEST_F(ReportFigures, TruthFigureShowsTheMedianOfMeasuredMinusTruth) {
  std::vector<double> diff;
  std::size_t n = 0;
  for (const auto& m : marks_) {
    if (m.truth_x_mm && (m.outcome == "ok" || m.outcome == "degraded")) {
      diff.push_back(std::hypot(m.error_x_mm - *m.truth_x_mm, m.error_y_mm - *m.truth_y_mm));
      ++n;
    }
  }
  ASSERT_GT(n, 40u);
  const double median = ref_quantile(diff, 0.5);
  const XmlElement svg = load("truth.svg");
  EXPECT_NEAR(svg.number("data-median-abs-diff-mm"), median, kCsvTol);
  EXPECT_EQ(svg.number("data-n"), static_cast<double>(n));
  char want[64];
  std::snprintf(want, sizeof want, "= %.3f mm", median);
  EXPECT_NE(svg.find_all("text", "title")[0]->text.find(want), std::string::npos);
  for (const XmlElement* panel : svg.find_all("g", "panel")) {
    const XmlElement *xa = nullptr, *ya = nullptr;
    for (const XmlElement* a : panel->find_all("g", "axis")) (a->at("data-axis") == "x" ? xa : ya) = a;
    ASSERT_TRUE(xa && ya);
    const auto map = [](const XmlElement* a, double pixel) {
      return a->number("data-value-lo") + (pixel - a->number("data-px-lo")) /
                                              (a->number("data-px-hi") - a->number("data-px-lo")) *
                                              (a->number("data-value-hi") - a->number("data-value-lo"));
    };
    const XmlElement& id = *panel->find_all("line", "identity").at(0);
    EXPECT_NEAR(map(xa, id.number("x1")), map(ya, id.number("y1")), 1e-2);
    EXPECT_NEAR(map(xa, id.number("x2")), map(ya, id.number("y2")), 1e-2);
    EXPECT_EQ(panel->find_all("circle", "point").size(), n);  // only run "true" has truth
  }
}

TEST_F(ReportFigures, TimelineShowsEachChecksMedianAndTheCorrection) {
  const XmlElement svg = load("timeline.svg");
  const XmlElement *xa = nullptr, *ya = nullptr;
  for (const XmlElement* a : svg.find_all("g", "axis")) (a->at("data-axis") == "x" ? xa : ya) = a;
  ASSERT_TRUE(xa && ya);
  EXPECT_EQ(xa->at("data-unit"), "s");
  const auto map = [](const XmlElement* a, double pixel) {
    return a->number("data-value-lo") + (pixel - a->number("data-px-lo")) /
                                            (a->number("data-px-hi") - a->number("data-px-lo")) *
                                            (a->number("data-value-hi") - a->number("data-value-lo"));
  };
  // The test's own per-check medians: the stamps are 1 s + 33 ms x check.
  std::map<std::pair<std::string, int>, std::vector<double>> totals;
  std::map<std::pair<std::string, int>, std::size_t> missing;
  for (const auto& m : marks_) {
    if (m.outcome == "ok" || m.outcome == "degraded") {
      totals[{m.run, m.check}].push_back(std::hypot(m.error_x_mm, m.error_y_mm));
    } else {
      ++missing[{m.run, m.check}];
    }
  }
  const auto circles = svg.find_all("circle", "check");
  EXPECT_EQ(circles.size(), totals.size());
  for (const XmlElement* c : circles) {
    const std::pair<std::string, int> key{c->at("data-run"), std::stoi(c->at("data-check"))};
    ASSERT_TRUE(totals.count(key));
    EXPECT_NEAR(c->number("data-median-mm"), ref_quantile(totals[key], 0.5), kCsvTol);
    EXPECT_EQ(c->number("data-n"), static_cast<double>(totals[key].size()));
    EXPECT_EQ(c->number("data-missing"), static_cast<double>(missing[key]));
    EXPECT_NEAR(c->number("data-time-s"), 0.033 * key.second, 1e-9);
    EXPECT_NEAR(map(xa, c->number("cx")), 0.033 * key.second, 1e-3);
    EXPECT_NEAR(map(ya, c->number("cy")), ref_quantile(totals[key], 0.5), 1e-2);
  }
  // The correction accepted at check 6 of run "given", and its all-missing last check.
  const auto applied = svg.find_all("line", "correction-applied");
  ASSERT_EQ(applied.size(), 1u);
  EXPECT_EQ(applied[0]->at("data-run"), "given");
  EXPECT_NEAR(applied[0]->number("data-time-s"), 0.033 * 6, 1e-9);
  const auto lost = svg.find_all("path", "check-missing");
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0]->at("data-check"), "18");
  EXPECT_EQ(lost[0]->at("data-missing"), "3");
}

TEST_F(ReportFigures, IndexReferencesTheFiguresAndTabulatesEachRun) {
  const XmlElement html = load("index.html");
  EXPECT_EQ(html.name, "html");
  std::set<std::string> imgs;
  for (const XmlElement* img : html.find_all("img")) {
    imgs.insert(img->at("src"));
    EXPECT_TRUE(std::filesystem::exists(dir_ + "/" + img->at("src"))) << img->at("src");
  }
  EXPECT_EQ(imgs, std::set<std::string>(files_.figures.begin(), files_.figures.end()));
  const auto tables = html.find_all("table", "run");
  ASSERT_EQ(tables.size(), 2u);
  EXPECT_EQ(tables[0]->at("data-run"), "true");
  EXPECT_EQ(tables[0]->find_all("tr").size(), 1u + 9u);  // header + groups
  EXPECT_EQ(tables[1]->find_all("tr").size(), 1u + 10u);
  // The "all" row of run "given": its missing count.
  for (const XmlElement* tr : tables[1]->find_all("tr")) {
    if (tr->has("data-dimension") && tr->at("data-dimension") == "all") {
      const auto tds = tr->find_all("td");
      EXPECT_EQ(tds.at(3)->text, std::to_string(expected_.at({"given", Dimension::all, "all"}).missing));
    }
  }
  const auto paper = html.find_all("table", "paper");
  ASSERT_EQ(paper.size(), 1u);
  EXPECT_EQ(paper[0]->find_all("th").size(), 3u + 2u);
  EXPECT_NE(paper[0]->all_text().find("within 0.5 cm"), std::string::npos);
}

TEST_F(ReportFigures, SummaryCsvHasARowPerRunGroupAndAxis) {
  const std::string text = testing::slurp(dir_ + "/summary.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), 1 + report_.groups.size() * 3);
  const GroupStatistics* g = report_.find("true", Dimension::distance, "1.0 m");
  char want[128];
  std::snprintf(want, sizeof want, "true,distance,1.0 m,1,total,%zu,%zu,%.9g,", g->total.n, g->total.missing,
                ref_quantile(expected_.at({"true", Dimension::distance, "1.0 m"}).t, 0.5));
  // Compared to 6 digits: the CSV cells and the recomputation agree that far.
  EXPECT_NE(text.find(std::string(want).substr(0, std::string(want).size() - 4)), std::string::npos) << want;
  const std::string ellipses = testing::slurp(dir_ + "/ellipses.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(ellipses.begin(), ellipses.end(), '\n')), 1 + report_.groups.size());
}

TEST_F(ReportFigures, PointCapThinsTheScatterButNotTheStatistics) {
  ReportSettings s = settings_;
  s.scatter_max_points = 10;
  const std::string svg_text = scatter_svg(report_, rows_, Dimension::surface, s);
  const XmlElement svg = testing::parse_xml(svg_text);
  for (const XmlElement* series : svg.find_all("g", "series")) {
    EXPECT_EQ(series->find_all("circle", "point").size(), 10u);
    EXPECT_EQ(series->at("data-drawn"), "10");
    EXPECT_GT(series->number("data-n"), 40.0);
  }
  for (const XmlElement* el : svg.find_all("ellipse", "cov-ellipse")) {
    const Expected& e = expected_.at({el->at("data-run"), Dimension::surface, el->at("data-group")});
    EXPECT_NEAR(el->number("data-mean-x-mm"), mean(e.x), kCsvTol);
  }
}

TEST_F(ReportFigures, FiguresCanBeTurnedOff) {
  ReportSettings s = settings_;
  s.scatter_plots = false;
  s.truth_plots = false;
  const auto figs = render_figures(report_, rows_, s);
  s.timeline_plots = false;
  ASSERT_EQ(figs.size(), 4u);  // the timeline still on
  const auto boxes_only = render_figures(report_, rows_, s);
  ASSERT_EQ(boxes_only.size(), 3u);
  for (const auto& f : boxes_only) EXPECT_EQ(f.file.rfind("box_", 0), 0u);
  EXPECT_TRUE(render_figures(build_report({}, s), {}, s).empty());
}

int run(const std::string& args) {
  const int status = std::system((std::string(MPAR_PROJECTION_REPORT_EXE) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ProjectionReportCommand, WritesTheFolderOrRefusesWithItsExitCode) {
  auto marks = hand_made_marks();
  std::vector<Mark> a(marks.begin(), marks.begin() + 60), b(marks.begin() + 60, marks.end());
  const std::string fa = testing::write_temp("a.csv", testing::csv(a));
  const std::string fb = testing::write_temp("b.csv", testing::csv(b));
  const std::string out = testing::temp_dir("cmd");
  EXPECT_EQ(run("--out " + out + " --angle_bin_deg 15 " + fa + " " + fb), 0);
  ASSERT_TRUE(std::filesystem::exists(out + "/index.html"));
  const XmlElement svg = testing::parse_xml(testing::slurp(out + "/box_angle.svg"));
  std::set<std::string> groups;
  for (const XmlElement* box : svg.find_all("g", "box")) groups.insert(box->at("data-group"));
  EXPECT_EQ(groups, (std::set<std::string>{"-30 deg", "0 deg", "30 deg"}));  // 15-degree bins: -32/-28 -> -30
  const std::string bad = testing::write_temp("bad.csv", testing::csv(a) + "oops\n");
  EXPECT_EQ(run("--out " + out + " " + fa + " " + bad), 1);
  EXPECT_EQ(run("--out " + out + " --distance_bin_m 0 " + fa), 2);
  EXPECT_EQ(run("--out " + out + " --no_such_setting 1 " + fa), 2);
  EXPECT_EQ(run("--out " + out), 2);
}

}  // namespace
}  // namespace mpar::projection_report
