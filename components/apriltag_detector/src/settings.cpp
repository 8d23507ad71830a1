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
  // libapriltag decimates by exactly 1.5 or by the integer part of the factor.
  const auto effective = [](double d) { return d == 1.5 || d == std::floor(d); };
  if (!std::isfinite(quad_decimate) || quad_decimate < 1.0 || !effective(quad_decimate)) {
    errors.push_back("quad_decimate: must be 1.5 or a whole number >= 1 (libapriltag truncates other factors)");
  }
  if (adaptive_decimation) {
    if (!std::isfinite(quad_decimate_max) || quad_decimate_max < quad_decimate || !effective(quad_decimate_max)) {
      errors.push_back("quad_decimate_max: must be 1.5 or a whole number >= quad_decimate");
    }
    if (!std::isfinite(adaptive_min_tag_edge_px) || adaptive_min_tag_edge_px <= 0.0) {
      errors.push_back("adaptive_min_tag_edge_px: must be finite and > 0");
    }
    if (adaptive_window_frames < 1 || adaptive_window_frames > 1000) {
      errors.push_back("adaptive_window_frames: must be in [1, 1000]");
    }
    if (adaptive_full_search_every < 0 || adaptive_full_search_every > 1000) {
      errors.push_back("adaptive_full_search_every: must be in [0, 1000]");
    }
  }
  if (nthreads < 1 || nthreads > 64) errors.push_back("nthreads: must be in [1, 64]");
  if (!std::isfinite(quad_sigma_px) || quad_sigma_px < 0.0) {
    errors.push_back("quad_sigma_px: must be finite and >= 0");
  }
  if (min_white_black_diff < 0 || min_white_black_diff > 255) {
    errors.push_back("min_white_black_diff: must be in [0, 255]");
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
