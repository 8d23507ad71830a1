// SPDX-License-Identifier: Apache-2.0
#include "mpar/outcome/outcome.hpp"

namespace mpar {

const char* code_name(Code code) {
  switch (code) {
    case Code::ok: return "ok";
    case Code::degraded: return "degraded";
    case Code::invalid_input: return "invalid_input";
    case Code::insufficient_data: return "insufficient_data";
    case Code::not_initialised: return "not_initialised";
    case Code::not_converged: return "not_converged";
    case Code::diverged: return "diverged";
    case Code::degenerate: return "degenerate";
    case Code::quality_gate: return "quality_gate";
    case Code::stale: return "stale";
    case Code::not_calibrated: return "not_calibrated";
    case Code::internal_error: return "internal_error";
  }
  return "unknown";
}

std::string Outcome::to_string() const {
  return detail.empty() ? std::string(code_name(code)) : std::string(code_name(code)) + ": " + detail;
}

}  // namespace mpar
