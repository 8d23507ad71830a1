// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include <mpar/params/param_table.hpp>

#include "mpar/projection_planar/fail_safe.hpp"
#include "mpar/renderer/renderer.hpp"

namespace mpar::projection_render {

/// textured: the model rendered from the projector (paper §3.2.2 "virtual camera");
/// line_pattern: points and polylines projected with eq. 1 over black (paper §4.2.2.1).
enum class RenderMode { textured, line_pattern };

const char* to_string(RenderMode mode);
/// "textured" | "line_pattern"; throws std::invalid_argument naming `key` otherwise.
RenderMode parse_render_mode(const std::string& text, const std::string& key = "mode");

/// How the generator renders. The table render_parameters() gives each field's rule and whether a
/// running generator takes a change (live: ProjectionRenderGenerator::update_live_settings);
/// `renderer` has its own table (render::renderer_parameters(), all at start-up) and `fail_safe`
/// projection_planar::fail_safe_parameters() (all live).
struct RenderGeneratorSettings {
  RenderMode mode = RenderMode::textured;

  // --- line pattern ---
  int line_thickness_px = 3;
  double point_radius_px = 6.0;  ///< filled disc per pattern point; 0 = points not drawn
  cv::Scalar line_colour_bgr{0, 255, 0};
  cv::Scalar point_colour_bgr{0, 0, 255};
  bool anti_aliased = true;  ///< cv::LINE_AA (sub-pixel accurate) instead of LINE_8
  /// A sample is visible if its projector z <= rendered model depth + this (depth-test slack for
  /// rasterised depth on oblique surfaces and for pattern points lying on the model surface).
  double occlusion_tolerance_m = 0.01;
  double sample_step_px = 2.0;  ///< spacing of depth-tested samples along segments
  /// Resolution of the occlusion depth map relative to the projector frame (1 = full).
  double depth_map_scale = 0.5;

  // --- textured ---
  /// Render the textured model at this fraction of the projector resolution and upsample
  /// (bilinear, pixel centres preserved): ~1/scale² fewer textured fragments for a softer frame.
  double textured_render_scale = 1.0;
  /// Render a coarse depth map too, so the fail-safe can check the depth range of what is shown;
  /// off = only the pose checks apply in textured mode.
  bool textured_depth_check = true;
  /// The depth-range map is rendered at 1/n of the projector resolution (a cheap extra pass;
  /// reading back full-resolution depth with the colour costs more).
  int depth_check_stride_px = 8;

  /// With a projector camera_info that has lens distortion: pre-distort the frame so the lens
  /// undoes it (line pattern: samples drawn at their distorted pixels; textured: remap).
  bool precompensate_distortion = false;

  render::RendererSettings renderer;
  projection_planar::FailSafeSettings fail_safe;

  /// Every violated rule as "<prefix>key = value: rule": this table's, the renderer's
  /// ("<prefix>renderer.") and the fail-safe's ("<prefix>fail_safe.").
  std::vector<std::string> violations(const std::string& key_prefix = "") const;
  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projection_render settings") const;
};

/// The parameter table of RenderGeneratorSettings without `renderer` and `fail_safe` (they have
/// their own tables).
const params::Table<RenderGeneratorSettings>& render_parameters();

/// The projection_render node's own parameter (the model file).
struct RenderNodeSettings {
  std::string bim_file = "params/bim_corner.yaml";  ///< BIM model file (share-relative or absolute)

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projection_render node settings") const;
};

/// The parameter table of RenderNodeSettings (read at start-up).
const params::Table<RenderNodeSettings>& render_node_parameters();

}  // namespace mpar::projection_render
