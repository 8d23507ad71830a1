// SPDX-License-Identifier: Apache-2.0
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

// A BGR colour as a 3-element double array parameter.
params::Field<RenderGeneratorSettings> colour(std::string name, cv::Scalar RenderGeneratorSettings::*member,
                                              std::string doc) {
  return params::computed<RenderGeneratorSettings, std::vector<double>>(
             std::move(name), "", std::move(doc),
             [member](const RenderGeneratorSettings& s) {
               const cv::Scalar& c = s.*member;
               return std::vector<double>{c[0], c[1], c[2]};
             },
             [member](RenderGeneratorSettings& s, const std::vector<double>& v) {
               if (v.size() != 3) {
                 throw std::invalid_argument("a colour is [b, g, r], got " + std::to_string(v.size()) + " values");
               }
               s.*member = cv::Scalar(v[0], v[1], v[2]);
             })
      .range(0.0, 255.0);
}

}  // namespace

const params::Table<RenderGeneratorSettings>& render_parameters() {
  using S = RenderGeneratorSettings;
  static const params::Table<S> table = {
      params::choice("mode", &S::mode, {{"textured", RenderMode::textured}, {"line_pattern", RenderMode::line_pattern}},
                     "textured: the model rendered from the projector; line_pattern: planned points and polylines, "
                     "depth-tested against the model"),
      params::field("line_thickness_px", &S::line_thickness_px, "px", "line pattern: width of the drawn lines")
          .range(1, 64)
          .live(),
      params::field("point_radius_px", &S::point_radius_px, "px",
                    "line pattern: radius of the disc drawn per point (0 = points not drawn, still depth-tested)")
          .range(0.0, 256.0)
          .live(),
      colour("line_colour_bgr", &S::line_colour_bgr, "line pattern: colour of the lines, [b, g, r]").live(),
      colour("point_colour_bgr", &S::point_colour_bgr, "line pattern: colour of the points, [b, g, r]").live(),
      params::field("anti_aliased", &S::anti_aliased, "",
                    "line pattern: LINE_AA (sub-pixel accurate) instead of LINE_8")
          .live(),
      params::field("occlusion_tolerance_m", &S::occlusion_tolerance_m, "m",
                    "line pattern: a sample is visible up to this far behind the rendered model depth")
          .range(0.0, 1.0)
          .live(),
      params::field(
          "sample_step_px", &S::sample_step_px, "px",
          "line pattern: spacing of the depth-tested samples along a segment (occlusion edges exact to one step)")
          .range(0.25, 100.0)
          .live(),
      params::field("depth_map_scale", &S::depth_map_scale, "",
                    "line pattern: occlusion depth map resolution relative to the projector frame")
          .range(0.05, 1.0),
      params::field("textured_render_scale", &S::textured_render_scale, "",
                    "textured: colour pass at this fraction of the projector resolution, upsampled (~1/scale^2 fewer "
                    "fragments, softer frame)")
          .range(0.25, 1.0),
      params::field("textured_depth_check", &S::textured_depth_check, "",
                    "textured: a coarse depth pass so that the fail-safe checks the content depth range")
          .live(),
      params::field("depth_check_stride_px", &S::depth_check_stride_px, "px",
                    "textured: the depth-range map is rendered at 1/n of the projector resolution")
          .range(1, 256),
      params::field("precompensate_distortion", &S::precompensate_distortion, "",
                    "pre-distort frames with the projector's lens model (camera_info with non-zero D)"),
  };
  return table;
}

std::vector<std::string> RenderGeneratorSettings::violations(const std::string& p) const {
  std::vector<std::string> out = params::violations(render_parameters(), *this, p);
  for (auto& v : renderer.violations(p + "renderer.")) out.push_back(std::move(v));
  for (auto& v : fail_safe.violations(p + "fail_safe.")) out.push_back(std::move(v));
  return out;
}

void RenderGeneratorSettings::validate(const std::string& source) const { params::throw_if_any(source, violations()); }

const params::Table<RenderNodeSettings>& render_node_parameters() {
  using S = RenderNodeSettings;
  static const params::Table<S> table = {
      params::field("bim_file", &S::bim_file, "",
                    "BIM model file: the meshes to render and the planned points and lines"),
  };
  return table;
}

void RenderNodeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(render_node_parameters(), *this);
  if (bim_file.empty()) errors.push_back("bim_file = \"\": must name a BIM model file");
  params::throw_if_any(source, errors);
}

}  // namespace mpar::projection_render
