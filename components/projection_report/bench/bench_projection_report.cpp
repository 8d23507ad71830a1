// SPDX-License-Identifier: Apache-2.0
// Report generation cost (issue 14: <= 30 s): a synthetic check CSV of N rows (default 50,000;
// the experiment-3 grid of 6 distances x 5 angles, 3 runs, 20 dots per check, 5 % missing, truth
// on every usable row) written to a temporary file, then read, grouped and written as the full
// report folder. Prints one table.
// Usage: bench_projection_report [ROWS] [--json FILE] [--keep DIR] (DIR: keep the CSV and the report there)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <mpar/bench/json_report.hpp>

#include "mpar/projection_report/check_csv.hpp"
#include "mpar/projection_report/figures.hpp"
#include "mpar/projection_report/report.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since_s(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string synthetic_csv(std::size_t rows) {
  std::string out = std::string(mpar::projection_report::kCheckCsvHeader) + "\n";
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const char* runs[] = {"true", "given", "given+correction"};
  const double distances[] = {0.9, 1.0, 1.1, 1.2, 1.3, 1.4};
  const double angles[] = {-30, -15, 0, 15, 30};
  char buf[512];
  std::size_t n = 0;
  for (int check = 0; n < rows; ++check) {
    const char* run = runs[check % 3];
    const double d = distances[(check / 3) % 6] + 0.01 * noise(rng), a = angles[(check / 18) % 5] + 0.5 * noise(rng);
    for (int m = 0; m < 20 && n < rows; ++m, ++n) {
      const double px = -0.45 + 0.225 * (m % 5), py = 0.15 + 0.07 * (m / 5);
      if (u(rng) < 0.05) {
        std::snprintf(buf, sizeof buf,
                      "%s,%d,%lld,wall,homography,%.4f,%.3f,%d,dot,%.4f,%.4f,quality_gate,\"occluded, roundness 0.5\""
                      ",,,,,,,,,off,0\n",
                      run, check, 1000000000LL + 33333333LL * check, d, a, m, px, py);
      } else {
        const double ex = 0.5 * noise(rng) + (d - 1.0) * 5.0, ey = 0.8 * noise(rng) - 1.0;
        const double tx = ex + 0.1 * noise(rng), ty = ey + 0.1 * noise(rng);
        std::snprintf(buf, sizeof buf,
                      "%s,%d,%lld,wall,homography,%.4f,%.3f,%d,dot,%.4f,%.4f,ok,,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                      "%.4f,off,0\n",
                      run, check, 1000000000LL + 33333333LL * check, d, a, m, px, py, px + ex / 1000, py + ey / 1000,
                      ex, ey, std::hypot(ex, ey), tx, ty, std::hypot(tx, ty));
      }
      out += buf;
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mpar::projection_report;
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  std::string keep;
  if (argc >= 3 && std::string(argv[argc - 2]) == "--keep") {
    keep = argv[argc - 1];
    argc -= 2;
  }
  if (argc > 2) {
    std::fprintf(stderr, "usage: %s [ROWS] [--json FILE] [--keep DIR]\n", argv[0]);
    return 2;
  }
  const std::size_t rows = argc == 2 ? static_cast<std::size_t>(std::strtoull(argv[1], nullptr, 10)) : 50000;
  const auto dir =
      keep.empty() ? std::filesystem::temp_directory_path() / ("bench_projection_report_" + std::to_string(::getpid()))
                   : std::filesystem::path(keep);
  std::filesystem::create_directories(dir);
  const std::string csv_path = (dir / "checks.csv").string();
  std::ofstream(csv_path, std::ios::binary) << synthetic_csv(rows);

  mpar::bench::JsonReport report("bench_projection_report",
                                 "check CSV -> report folder (read, group, statistics, 7 SVG figures, HTML, summary)");
  report.setting("rows", static_cast<std::int64_t>(rows));
  auto& table = report.table("report stages (one run)", {"stage", "s"});
  const ReportSettings settings;
  const auto t0 = Clock::now();
  const auto parsed = read_check_csv(csv_path);
  const double t_read = since_s(t0);
  const auto t1 = Clock::now();
  const Report rep = build_report(parsed, settings);
  const double t_stats = since_s(t1);
  const auto t2 = Clock::now();
  const ReportFiles files = write_report(rep, parsed, settings, (dir / "report").string());
  const double t_write = since_s(t2);
  const double total = since_s(t0);
  std::uintmax_t bytes = 0;
  for (const auto& f : files.figures) bytes += std::filesystem::file_size(dir / "report" / f);
  std::printf("%-40s %10s\n", "stage", "s");
  const std::pair<const char*, double> stages[] = {{"read + parse CSV", t_read},
                                                   {"group + statistics", t_stats},
                                                   {"figures + HTML + summary written", t_write},
                                                   {"total", total}};
  for (const auto& [name, s] : stages) {
    std::printf("%-40s %10.3f\n", name, s);
    table.row({name, s});
  }
  std::printf("%zu rows, %zu groups, %zu figures (%.1f MB of SVG)\n", parsed.size(), rep.groups.size(),
              files.figures.size(), static_cast<double>(bytes) / 1e6);
  report.setting("groups", static_cast<std::int64_t>(rep.groups.size()));
  report.setting("svg_megabytes", static_cast<double>(bytes) / 1e6);
  const bool met = report.target("report generation, 50,000 rows", total, "<=", 30.0, "s");
  if (keep.empty()) std::filesystem::remove_all(dir);
  return report.write(json) && met ? 0 : 1;
}
