// SPDX-License-Identifier: Apache-2.0
#include "report_test_data.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace mpar::projection_report::testing {

const char* const kHeader =
    "run,check,stamp_ns,surface,mapping,distance_m,angle_deg,mark,kind,planned_x_m,planned_y_m,outcome,reason,"
    "measured_x_m,measured_y_m,error_x_mm,error_y_mm,error_mm,truth_error_x_mm,truth_error_y_mm,truth_error_mm,"
    "correction_state,corrections_applied";

std::string line(const Mark& m) {
  const double px = -0.4 + 0.2 * (m.mark % 5), py = 0.15 + 0.07 * (m.mark / 5);
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s,%d,%lld,%s,homography,%.6f,%.6f,%d,dot,%.6f,%.6f,%s,", m.run.c_str(), m.check,
                1000000000LL + 33000000LL * m.check, m.surface.c_str(), m.distance_m, m.angle_deg, m.mark, px, py,
                m.outcome.c_str());
  std::string out = buf;
  // The reason, quoted as the format says when it holds a comma or a quote.
  if (m.reason.find_first_of(",\"\n") != std::string::npos) {
    out += '"';
    for (const char c : m.reason) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    out += '"';
  } else {
    out += m.reason;
  }
  const bool usable = m.outcome == "ok" || m.outcome == "degraded";
  if (usable) {
    std::snprintf(buf, sizeof buf, ",%.9f,%.9f,%.9g,%.9g,%.9g", px + m.error_x_mm / 1000.0, py + m.error_y_mm / 1000.0,
                  m.error_x_mm, m.error_y_mm, std::hypot(m.error_x_mm, m.error_y_mm));
    out += buf;
  } else {
    out += ",,,,,";
  }
  if (m.truth_x_mm && m.truth_y_mm) {
    std::snprintf(buf, sizeof buf, ",%.9g,%.9g,%.9g", *m.truth_x_mm, *m.truth_y_mm,
                  std::hypot(*m.truth_x_mm, *m.truth_y_mm));
    out += buf;
  } else {
    out += ",,,";
  }
  return out + "," + m.correction_state + "," + std::to_string(m.corrections_applied);
}

std::string csv(const std::vector<Mark>& marks) {
  std::string out = std::string(kHeader) + "\n";
  for (const auto& m : marks) out += line(m) + "\n";
  return out;
}

namespace {

// Every directory the tests made, removed when the test program ends.
struct Cleaner {
  std::vector<std::filesystem::path> dirs;
  ~Cleaner() {
    std::error_code ec;
    for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
  }
};
Cleaner& cleaner() {
  static Cleaner c;
  return c;
}

}  // namespace

std::string temp_dir(const std::string& tag) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mpar_report_test_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  cleaner().dirs.push_back(dir);
  return dir.string();
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = temp_dir("csv") + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double ref_quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = (v.size() - 1) * p;
  const std::size_t i = static_cast<std::size_t>(h);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - i) * (v[i + 1] - v[i]);
}

}  // namespace mpar::projection_report::testing
