// SPDX-License-Identifier: Apache-2.0
#pragma once

// Check CSV text written by the tests themselves (not by any MPAR writer): hand-made rows whose
// statistics the tests know.

#include <optional>
#include <string>
#include <vector>

namespace mpar::projection_report::testing {

/// The header, typed out again here: the test must not take it from the code under test.
extern const char* const kHeader;

/// One hand-made mark.
struct Mark {
  std::string run = "true";
  int check = 0;
  std::string surface = "wall";
  double distance_m = 1.0;
  double angle_deg = 0.0;
  int mark = 0;
  std::string outcome = "ok";
  std::string reason;
  double error_x_mm = 0.0, error_y_mm = 0.0;  ///< written only when the outcome is usable
  std::optional<double> truth_x_mm, truth_y_mm;
  std::string correction_state = "off";
  int corrections_applied = 0;
};

/// One CSV line (no line end): planned position from the mark index, measured = planned + error,
/// error_mm = hypot; truth columns when given; empty measured cells when not usable.
std::string line(const Mark& m);

/// The header and the lines, each ending in "\n".
std::string csv(const std::vector<Mark>& marks);

/// Writes `text` to a new file in a fresh temporary directory; returns its path.
std::string write_temp(const std::string& name, const std::string& text);
/// A fresh empty temporary directory (removed when the test program ends).
std::string temp_dir(const std::string& tag);
/// The whole file.
std::string slurp(const std::string& path);

/// Type-7 quantile computed from scratch (the test's own, not the library's).
double ref_quantile(std::vector<double> v, double p);

}  // namespace mpar::projection_report::testing
