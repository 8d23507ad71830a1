// SPDX-License-Identifier: Apache-2.0
#pragma once

// The one per-frame outcome every core returns (detector, pose, registration, tracker, fail-safe):
// a code a program can branch and a test can assert on, and a detail string for people. Cores
// never throw on a bad frame; they return an Outcome that is not ok. Middleware-free.

#include <cstdint>
#include <string>
#include <utility>

namespace mpar {

/// Why a frame gave a degraded result or none. Stable: tests, logs and dashboards use the names.
enum class Code : std::uint8_t {
  ok = 0,             ///< a full-quality result
  degraded,           ///< a usable result with a warning in the detail (large residual, jump, ...)
  invalid_input,      ///< malformed input: wrong encoding, NaN, non-finite stamp, empty image
  insufficient_data,  ///< too few tags, corners or points to solve
  not_initialised,    ///< no prior or model to start from (no target, no tag pose yet)
  not_converged,      ///< an iterative solve ran out of iterations
  diverged,           ///< the solve moved farther from its start than allowed
  degenerate,         ///< the geometry leaves a direction unconstrained
  quality_gate,       ///< a result exists but fails a quality bound (RMSE, inlier ratio)
  stale,              ///< inputs too old or out of step with each other
  not_calibrated,     ///< a calibration the result needs is missing
  internal_error,     ///< a library call failed or threw
};

/// "ok", "degraded", "invalid_input", ... (the enumerator's name).
const char* code_name(Code code);

/// A code and, unless ok, a detail that names the input and the rule it broke.
struct Outcome {
  Code code = Code::ok;
  std::string detail;

  /// Full quality.
  bool ok() const { return code == Code::ok; }
  /// A result to use: ok or degraded.
  bool usable() const { return code == Code::ok || code == Code::degraded; }

  static Outcome success() { return {}; }
  static Outcome failure(Code code, std::string detail) { return Outcome{code, std::move(detail)}; }
  /// "<code name>: <detail>" (or just the name).
  std::string to_string() const;
};

}  // namespace mpar
