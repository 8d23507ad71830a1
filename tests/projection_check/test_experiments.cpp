// SPDX-License-Identifier: Apache-2.0
// The paper's experiments 3 and 4 measured by the rig's own camera (issue 14), closed loop on the
// simulated rig under mpar_launch (bringup/experiment3|4.launch.yaml, lock-step): the check CSV's
// camera-measured errors against the simulator's truth in the same rows (the validation), the
// accuracy with the true and with the given calibration, the closed-loop correction of the given
// one, and the corner's ray-cast mapping with marks the model hides reported. The CSV is read here
// by the test's own parser, by its header.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "../support/closed_loop.hpp"

using mpar_test::run_launch;
using mpar_test::slurp;

namespace {

using mpar_test::CsvRow;

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct LaunchRun {
  std::vector<CsvRow> rows;
  std::string log;
  std::string dir;
};

LaunchRun run_experiment(const std::string& experiment, const std::string& frames, const std::string& name,
                         const std::vector<std::string>& extra) {
  const std::string dir = ::testing::TempDir() + experiment + "_" + name + "_" + std::to_string(getpid());
  const std::string log = dir + ".log";
  std::vector<std::string> args = {std::string(MPAR_BRINGUP_DIR) + "/" + experiment + ".launch.yaml",
                                   "frames:=" + frames, "output_dir:=" + dir, "ns:=/" + experiment + "_" + name};
  args.insert(args.end(), extra.begin(), extra.end());
  const int code = run_launch(args, log, 600);
  LaunchRun r;
  r.dir = dir;
  r.log = slurp(log);
  EXPECT_EQ(code, 0) << r.log;
  std::string bad_rows;
  r.rows = mpar_test::read_csv_rows(dir + "/projection_check.csv", bad_rows);
  EXPECT_TRUE(bad_rows.empty()) << bad_rows;
  EXPECT_TRUE(std::ifstream(dir + "/report/index.html").good()) << "no report in " << dir;
  return r;
}

LaunchRun run_experiment3(const std::string& name, const std::vector<std::string>& extra) {
  return run_experiment("experiment3", "324", name, extra);
}

// The measured (camera) and truth errors of the measured rows, optionally after a sim time.
struct Errors {
  std::vector<double> measured_mm, truth_mm, difference_mm;
  int rows = 0, measured = 0;
};

Errors errors_of(const std::vector<CsvRow>& rows, double after_s = -1.0) {
  Errors e;
  for (const CsvRow& r : rows) {
    if (std::stod(r.at("stamp_ns")) * 1e-9 < after_s) continue;
    ++e.rows;
    if (r.at("error_mm").empty()) continue;
    ++e.measured;
    e.measured_mm.push_back(std::stod(r.at("error_mm")));
    if (r.at("truth_error_mm").empty()) continue;
    e.truth_mm.push_back(std::stod(r.at("truth_error_mm")));
    e.difference_mm.push_back(std::hypot(std::stod(r.at("error_x_mm")) - std::stod(r.at("truth_error_x_mm")),
                                         std::stod(r.at("error_y_mm")) - std::stod(r.at("truth_error_y_mm"))));
  }
  return e;
}

}  // namespace

// True calibration: the camera's measurement agrees with the truth, and both are small.
TEST(Experiment3, CameraMeasurementAgreesWithTheTruth) {
  const LaunchRun run = run_experiment3("true", {});
  const Errors e = errors_of(run.rows);
  std::printf(
      "true calibration: %d rows, %d measured; camera median %.3f mm, truth median %.3f mm, "
      "|camera - truth| median %.3f mm\n",
      e.rows, e.measured, median(e.measured_mm), median(e.truth_mm), median(e.difference_mm));
  ASSERT_GT(e.rows, 0) << run.log;
  // Measured 2026-12-18, two runs: 2574-2646 rows (143-147 checks x 18 marks; which frames are
  // checks varies a little with the order the content and camera messages arrive in), 1842-2004
  // measured; the rest moved between reference and marks (sweep steps) or fell outside the
  // projector. The bounds are the issue's; the measured figures are close to them.
  EXPECT_GT(e.measured, e.rows / 2);
  EXPECT_LE(median(e.difference_mm), 0.3);  // measured 0.249-0.261 (dots 0.244, tag corners 0.341)
  EXPECT_LE(median(e.measured_mm), 1.0);    // measured 0.210-0.223 (truth 0.107-0.111)
  // Both kinds of mark were measured: the dots and the paper's projected tag.
  int dots = 0, corners = 0;
  for (const CsvRow& r : run.rows) {
    if (r.at("error_mm").empty()) continue;
    (r.at("kind") == "dot" ? dots : corners) += 1;
  }
  EXPECT_GT(dots, 0);
  EXPECT_GT(corners, 0);
}

// The given calibration (1 % focal, 2 mm, 0.3 deg off) without correction: millimetres off, and
// the camera sees it as the truth does; with correction the error comes down within 3 s of sim
// time and stays down through the rest of the sweep.
TEST(Experiment3, CorrectionOfTheGivenCalibration) {
  // This run interleaves the checks with the content: a check (dark, marks) after every 4 frames.
  const LaunchRun given = run_experiment3("given", {"rig_file:=params/sim_rig_experiment3_given.yaml",
                                                    "run_label:=given", "check_mode:=interleaved", "check_period:=4"});
  const Errors g = errors_of(given.rows);
  std::set<std::string> checks;
  for (const CsvRow& r : given.rows) checks.insert(r.at("check"));
  const LaunchRun fixed = run_experiment3("corrected", {"rig_file:=params/sim_rig_experiment3_given.yaml",
                                                        "run_label:=given+correction", "correction:=true"});
  const Errors c = errors_of(fixed.rows, 3.0);
  int applied = 0;
  for (const CsvRow& r : fixed.rows) applied = std::max(applied, std::stoi(r.at("corrections_applied")));
  std::printf(
      "given (interleaved): %zu checks, camera median %.3f mm, truth %.3f mm, |camera - truth| %.3f mm; "
      "given+correction after 3 s: camera median %.3f mm, truth %.3f mm, %d corrections\n",
      checks.size(), median(g.measured_mm), median(g.truth_mm), median(g.difference_mm), median(c.measured_mm),
      median(c.truth_mm), applied);
  // 324 frames, a check taking 2 of every 6: at most 54. Measured 45-53: when a content frame
  // reaches the node before its camera frame the dark frame is shown once more (under load more
  // often). The bound only asks that checks ran between content frames throughout the sweep.
  EXPECT_GE(checks.size(), 30u);
  EXPECT_LE(checks.size(), 60u);
  ASSERT_GT(g.measured, 0) << given.log;
  ASSERT_GT(c.measured, 0) << fixed.log;
  // Measured 2026-12-18, two runs: given 5.09 mm (truth) / 4.85-4.86 mm (camera); corrected after
  // 3 s 0.206-0.319 / 0.263-0.267 mm; 2-3 corrections applied, the first at 0.5 s of sim time.
  // Bounds: the issue's.
  EXPECT_GE(median(g.truth_mm), 2.0);  // several mm without correction
  EXPECT_LE(median(g.difference_mm), 0.3);
  EXPECT_GE(applied, 1);
  EXPECT_LE(median(c.truth_mm), 1.0);
  EXPECT_LE(median(c.measured_mm), 1.0);
  // The correction reached the pipeline, not only the check's own marks: the evaluator's truth of
  // the content (drawn by projection_planar from planar_pose's pose, both on correction/ topics)
  // over the whole sweep. Measured: given 4.91 mm, corrected 0.173 mm (a few frames before
  // the first correction are in it).
  const auto given_content = mpar_test::read_csv(given.dir + "/projection_error.csv");
  const auto fixed_content = mpar_test::read_csv(fixed.dir + "/projection_error.csv");
  ASSERT_EQ(fixed_content.count("pose/tracking"), 1u) << fixed.log;
  const double content_given_mm = given_content.at("pose/tracking").at("all/all").median_mm;
  const double content_fixed_mm = fixed_content.at("pose/tracking").at("all/all").median_mm;
  std::printf("content (evaluator): given %.3f mm, given+correction %.3f mm\n", content_given_mm, content_fixed_mm);
  EXPECT_GE(content_given_mm, 2.0);
  EXPECT_LE(content_fixed_mm, 1.0);
}

// The corner: dots on the floor and both walls, mapped by the ICP pose's ray onto each plane.
// Floor dots that box_large hides from the projector at some poses are reported as not reachable,
// naming the box; they are never measured on the box as if it were the floor.
TEST(Experiment4, RayCastMeasurementAgreesWithTheTruthOnEveryPlane) {
  const LaunchRun run = run_experiment("experiment4", "135", "true", {});
  const Errors e = errors_of(run.rows);
  std::printf("experiment 4: %d rows, %d measured; camera median %.3f mm, truth %.3f mm, |camera - truth| %.3f mm\n",
              e.rows, e.measured, median(e.measured_mm), median(e.truth_mm), median(e.difference_mm));
  ASSERT_GT(e.measured, 0) << run.log;
  // Measured 2026-12-18, two runs: 992-1008 rows (62-63 checks x 16 dots), 735-749 measured;
  // camera 0.204-0.207 mm, truth 0.128-0.135 mm, |camera - truth| 0.191-0.196 mm (floor 0.226,
  // wall_a 0.195, wall_b 0.189).
  EXPECT_LE(median(e.difference_mm), 0.3);
  EXPECT_LE(median(e.measured_mm), 0.6);
  std::map<std::string, int> measured;
  int unreachable = 0;
  for (const CsvRow& r : run.rows) {
    if (!r.at("error_mm").empty()) ++measured[r.at("surface")];
    if (r.at("reason").find("'box_large' is in the way") != std::string::npos) {
      ++unreachable;
      EXPECT_EQ(r.at("surface"), "floor");
      EXPECT_EQ(r.at("outcome"), "insufficient_data");
    }
  }
  EXPECT_GT(measured["floor"], 20);    // measured 76
  EXPECT_GT(measured["wall_a"], 100);  // 332
  EXPECT_GT(measured["wall_b"], 100);  // 327
  EXPECT_GT(unreachable, 20);          // 137
}
