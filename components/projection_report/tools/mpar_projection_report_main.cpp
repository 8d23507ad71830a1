// SPDX-License-Identifier: Apache-2.0
// mpar_projection_report: check CSVs (issue 14) -> a report folder (SVG figures, index.html,
// summary.csv, ellipses.csv). Settings are the parameter table's names as options.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpar/projection_report/check_csv.hpp"
#include "mpar/projection_report/report.hpp"

namespace {

using namespace mpar::projection_report;

void usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s --out DIR [--<setting> VALUE ...] CHECK.csv [CHECK.csv ...]\n"
               "Reads check CSVs (runs may be spread over several files) and writes DIR/index.html,\n"
               "DIR/summary.csv, DIR/ellipses.csv and the SVG figures. Settings (defaults in brackets):\n",
               argv0);
  const ReportSettings defaults;
  for (const auto& f : report_parameters()) {
    std::fprintf(stderr, "  --%-20s %s [%s]\n", f.name.c_str(), f.doc.c_str(),
                 mpar::params::to_string(f.get(defaults)).c_str());
  }
}

/// VALUE as the field's type (the type of its default), or throws std::invalid_argument.
mpar::params::Value parse_value(const mpar::params::Value& like, const std::string& text) {
  std::size_t used = 0;
  if (std::holds_alternative<bool>(like)) {
    if (text == "true") return true;
    if (text == "false") return false;
    throw std::invalid_argument("\"" + text + "\" is not true or false");
  }
  if (std::holds_alternative<std::int64_t>(like)) {
    const long long v = std::stoll(text, &used);
    if (used != text.size()) throw std::invalid_argument("\"" + text + "\" is not an integer");
    return static_cast<std::int64_t>(v);
  }
  if (std::holds_alternative<double>(like)) {
    const double v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument("\"" + text + "\" is not a number");
    return v;
  }
  if (std::holds_alternative<std::string>(like)) return text;
  throw std::invalid_argument("list settings are not options");
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir;
  std::vector<std::string> csvs;
  ReportSettings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      usage(argv[0]);
      return 0;
    }
    if (a.rfind("--", 0) != 0) {
      csvs.push_back(a);
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s: %s needs a value\n", argv[0], a.c_str());
      return 2;
    }
    const std::string value = argv[++i];
    if (a == "--out") {
      out_dir = value;
      continue;
    }
    const auto* field = mpar::params::find(report_parameters(), a.substr(2));
    if (field == nullptr) {
      std::fprintf(stderr, "%s: unknown option %s (see --help)\n", argv[0], a.c_str());
      return 2;
    }
    try {
      field->set(settings, parse_value(field->get(settings), value));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s: %s\n", argv[0], a.c_str(), e.what());
      return 2;
    }
  }
  if (out_dir.empty() || csvs.empty()) {
    usage(argv[0]);
    return 2;
  }
  try {
    settings.validate("mpar_projection_report options");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const std::vector<CheckRow> rows = read_check_csvs(csvs);
    const Report report = build_report(rows, settings);
    const ReportFiles files = write_report(report, rows, settings, out_dir);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%zu rows, %zu run(s), %zu with ground truth; %zu figures; %s/%s written in %.2f s\n", report.rows,
                report.runs.size(), report.truth_rows, files.figures.size(), out_dir.c_str(), files.index.c_str(), s);
    return 0;
  } catch (const CsvError& e) {
    std::fprintf(stderr, "%s: refused: %s\n", argv[0], e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 1;
  }
}
