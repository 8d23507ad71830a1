#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mpar/planar_pose/pose_estimator.hpp"

namespace mpar::planar_pose {

std::optional<PoseMethod> parse_pose_method(const std::string& name) {
  if (name == "homography") return PoseMethod::homography;
  if (name == "refined") return PoseMethod::refined;
  return std::nullopt;
}

const char* to_string(PoseMethod method) {
  return method == PoseMethod::homography ? "homography" : "refined";
}

const char* to_string(TrackingStatus status) {
  switch (status) {
    case TrackingStatus::ok:
      return "ok";
    case TrackingStatus::degraded:
      return "degraded";
    case TrackingStatus::lost:
      break;
  }
  return "lost";
}

void PoseSettings::validate(const std::string& source) const {
  std::vector<std::string> errors;
  auto positive = [&](double v, const char* key) {
    if (!std::isfinite(v) || v <= 0.0) errors.push_back(std::string(key) + ": must be finite and > 0");
  };
  if (!parse_pose_method(method)) errors.push_back("method: '" + method + "' is not homography or refined");
  if (min_tags < 1) errors.push_back("min_tags: must be >= 1");
  if (min_tags_ok < min_tags) errors.push_back("min_tags_ok: must be >= min_tags");
  positive(max_rms_px, "max_rms_px");
  positive(warn_rms_px, "warn_rms_px");
  if (std::isfinite(warn_rms_px) && std::isfinite(max_rms_px) && warn_rms_px > max_rms_px) {
    errors.push_back("warn_rms_px: must be <= max_rms_px");
  }
  positive(max_jump_m, "max_jump_m");
  positive(max_jump_rad, "max_jump_rad");
  if (!std::isfinite(jump_window_s) || jump_window_s < 0.0) errors.push_back("jump_window_s: must be finite and >= 0");
  positive(covariance_min_sigma_px, "covariance_min_sigma_px");
  auto non_negative = [&](double v, const char* key) {
    if (!std::isfinite(v) || v < 0.0) errors.push_back(std::string(key) + ": must be finite and >= 0 (0 = off)");
  };
  non_negative(border_margin_px, "border_margin_px");
  non_negative(huber_delta_px, "huber_delta_px");
  non_negative(outlier_factor, "outlier_factor");
  if (std::isfinite(outlier_factor) && outlier_factor > 0.0 && outlier_factor < 1.0) {
    errors.push_back("outlier_factor: must be >= 1 (times the median residual) or 0 (off)");
  }
  non_negative(outlier_min_px, "outlier_min_px");
  if (errors.empty()) return;
  std::ostringstream out;
  out << source << ": ";
  for (std::size_t i = 0; i < errors.size(); ++i) out << (i ? "; " : "") << errors[i];
  throw std::invalid_argument(out.str());
}

}  // namespace mpar::planar_pose
