#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpar/apriltag_detector/detector.hpp"

namespace mpar::apriltag {

void DetectorSettings::validate(const std::string& source) const {
  std::vector<std::string> errors;
  if (!is_supported_family(family)) {
    std::string list;
    for (const auto& name : supported_families()) list += (list.empty() ? "" : ", ") + name;
    errors.push_back("family: '" + family + "' is not one of " + list);
  }
  if (!std::isfinite(quad_decimate) || quad_decimate < 1.0) {
    errors.push_back("quad_decimate: must be finite and >= 1");
  }
  if (nthreads < 1 || nthreads > 64) errors.push_back("nthreads: must be in [1, 64]");
  if (!std::isfinite(quad_sigma_px) || quad_sigma_px < 0.0) {
    errors.push_back("quad_sigma_px: must be finite and >= 0");
  }
  if (max_hamming < 0 || max_hamming > 3) errors.push_back("max_hamming: must be in [0, 3]");
  if (!std::isfinite(decode_sharpening) || decode_sharpening < 0.0) {
    errors.push_back("decode_sharpening: must be finite and >= 0");
  }
  if (!std::isfinite(min_decision_margin) || min_decision_margin < 0.0) {
    errors.push_back("min_decision_margin: must be finite and >= 0");
  }
  if (errors.empty()) return;
  std::ostringstream out;
  out << (source.empty() ? std::string("apriltag detector settings") : source) << ": ";
  for (std::size_t i = 0; i < errors.size(); ++i) out << (i ? "; " : "") << errors[i];
  throw std::invalid_argument(out.str());
}

}  // namespace mpar::apriltag
