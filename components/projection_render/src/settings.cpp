#include "mpar/projection_render/settings.hpp"

#include <cmath>
#include <stdexcept>

namespace mpar::projection_render {

const char* to_string(RenderMode mode) { return mode == RenderMode::textured ? "textured" : "line_pattern"; }

RenderMode parse_render_mode(const std::string& text, const std::string& key) {
  if (text == "textured") return RenderMode::textured;
  if (text == "line_pattern") return RenderMode::line_pattern;
  throw std::invalid_argument(key + ": '" + text + "' is not textured or line_pattern");
}

namespace {

bool is_colour(const cv::Scalar& c) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c[i]) || c[i] < 0.0 || c[i] > 255.0) return false;
  }
  return true;
}

}  // namespace

std::vector<std::string> RenderGeneratorSettings::violations(const std::string& p) const {
  std::vector<std::string> out;
  auto rule = [&](bool ok, const std::string& text) {
    if (!ok) out.push_back(p + text);
  };
  rule(mode == RenderMode::textured || mode == RenderMode::line_pattern, "mode: must be textured or line_pattern");
  rule(line_thickness_px >= 1 && line_thickness_px <= 64, "line_thickness_px: must be in [1, 64]");
  rule(std::isfinite(point_radius_px) && point_radius_px >= 0.0 && point_radius_px <= 256.0,
       "point_radius_px: must be in [0, 256]");
  rule(is_colour(line_colour_bgr), "line_colour_bgr: each channel must be in [0, 255]");
  rule(is_colour(point_colour_bgr), "point_colour_bgr: each channel must be in [0, 255]");
  rule(std::isfinite(occlusion_tolerance_m) && occlusion_tolerance_m >= 0.0 && occlusion_tolerance_m <= 1.0,
       "occlusion_tolerance_m: must be in [0, 1]");
  rule(std::isfinite(sample_step_px) && sample_step_px >= 0.25 && sample_step_px <= 100.0,
       "sample_step_px: must be in [0.25, 100]");
  rule(std::isfinite(depth_map_scale) && depth_map_scale >= 0.05 && depth_map_scale <= 1.0,
       "depth_map_scale: must be in [0.05, 1]");
  rule(std::isfinite(textured_render_scale) && textured_render_scale >= 0.25 && textured_render_scale <= 1.0,
       "textured_render_scale: must be in [0.25, 1]");
  rule(depth_check_stride_px >= 1 && depth_check_stride_px <= 256, "depth_check_stride_px: must be in [1, 256]");
  for (const auto& v : renderer.violations(p)) out.push_back(v);
  try {
    fail_safe.validate("");
  } catch (const std::invalid_argument& e) {
    // FailSafeSettings reports ": a; b"; keep its rules, under our key prefix.
    std::string text = e.what();
    if (text.rfind(": ", 0) == 0) text = text.substr(2);
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t end = text.find("; ", start);
      out.push_back(p + "fail_safe." + text.substr(start, end == std::string::npos ? std::string::npos : end - start));
      if (end == std::string::npos) break;
      start = end + 2;
    }
  }
  return out;
}

void RenderGeneratorSettings::validate(const std::string& source) const {
  const auto bad = violations();
  if (bad.empty()) return;
  std::string text = source + ":";
  for (const auto& b : bad) text += "\n  " + b;
  throw std::invalid_argument(text);
}

}  // namespace mpar::projection_render
