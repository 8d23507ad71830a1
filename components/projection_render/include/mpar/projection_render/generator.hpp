// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "mpar/planar_pose/camera_info.hpp"
#include "mpar/projection_planar/fail_safe.hpp"
#include "mpar/projection_render/line_pattern.hpp"
#include "mpar/projection_render/settings.hpp"
#include "mpar/renderer/camera_model.hpp"
#include "mpar/renderer/mesh.hpp"

namespace mpar::projection_render {

struct RenderStats {
  double render_ms = 0.0;  ///< GL pass(es) + read-back
  double draw_ms = 0.0;    ///< line pattern: projection, depth tests and drawing
  double total_ms = 0.0;
  int points_visible = 0;
  int points_occluded = 0;
  int points_outside = 0;     ///< behind the projector or off the frame
  int segments_visible = 0;   ///< segments with at least one visible sample
  int segments_occluded = 0;  ///< segments in the frustum whose samples are all occluded
  int segments_outside = 0;   ///< segments entirely outside the frustum
  int samples_visible = 0;
  int samples_occluded = 0;
  /// Depth range (projector z) of the content that is shown; NaN if nothing is in view.
  double min_depth_m = 0.0;
  double max_depth_m = 0.0;
};

/// One projector frame. `outcome`: the fail-safe's decision (projection_planar::FailSafeDecision:
/// ok, degraded = shown on a degraded pose, or why it was withheld), or internal_error when the
/// render failed.
struct GeneratedFrame {
  Outcome outcome = Outcome::failure(Code::not_initialised, "not generated");
  RenderStats stats;
  /// The frame shows the content (ok or degraded); otherwise it is the fallback frame.
  bool content_shown() const { return outcome.usable(); }
};

/// Projection generator for non-planar surfaces: renders the textured model from the projector
/// pose with K_p, or the line pattern (eq. 1 with depth-tested occlusion against the model),
/// behind the planar generator's fail-safe. Owns an offscreen GL context: use from one thread.
class ProjectionRenderGenerator {
 public:
  /// Throws std::invalid_argument on invalid settings, an empty model, non-finite vertices or
  /// pattern points, an empty pattern in line-pattern mode or invalid projector intrinsics;
  /// std::runtime_error if the renderer cannot be created.
  ProjectionRenderGenerator(const RenderGeneratorSettings& settings,
                            const std::vector<render::Mesh>& model_meshes_world, LinePattern pattern,
                            const render::PinholeIntrinsics& projector);
  /// The projector as its camera_info describes it (K, size, lens); `near_m`/`far_m` clip the
  /// render. With settings.precompensate_distortion and a distorted lens, frames are pre-distorted
  /// (textured: a remap map built here, ~1-2 s at 1080p). Throws as above, also for an invalid
  /// camera_info.
  ProjectionRenderGenerator(const RenderGeneratorSettings& settings,
                            const std::vector<render::Mesh>& model_meshes_world, LinePattern pattern,
                            const planar_pose::CameraInfo& projector_info, double near_m = 0.1, double far_m = 10.0);
  ~ProjectionRenderGenerator();
  ProjectionRenderGenerator(const ProjectionRenderGenerator&) = delete;
  ProjectionRenderGenerator& operator=(const ProjectionRenderGenerator&) = delete;

  /// Writes the projector frame (CV_8UC3 BGR, projector size) for `pose` at `now_s` into `frame`
  /// (reused when it already has that size). Never throws for per-frame problems: a stale, lost
  /// or implausible pose, content depth out of range, or a render failure gives the fallback
  /// frame and an outcome that is not usable.
  GeneratedFrame generate(const projection_planar::PoseInput& pose, double now_s, cv::Mat& frame);

  /// Takes the live() fields of render_parameters() and the fail-safe settings (all live) from the
  /// next frame on. Throws std::invalid_argument if `settings` is invalid or differs in a field
  /// read at construction (mode, map scales, lens, renderer), and keeps the old settings.
  void update_live_settings(const RenderGeneratorSettings& settings);

  /// The last depth map rendered (projector z, CV_32F, NaN = no model): the occlusion map of a
  /// line-pattern frame or the coarse depth-range map of a textured frame.
  const cv::Mat& last_depth_map() const { return depth_; }
  const RenderGeneratorSettings& settings() const { return settings_; }
  const render::PinholeIntrinsics& projector() const { return projector_; }
  const LinePattern& pattern() const { return pattern_; }
  std::string backend_description() const;

 private:
  void render_textured(const Eigen::Isometry3d& T_projector_world, cv::Mat& frame, RenderStats& stats);
  void render_line_pattern(const Eigen::Isometry3d& T_projector_world, cv::Mat& frame, RenderStats& stats);

  std::vector<Eigen::Vector2d> physical_pixels(const std::vector<Eigen::Vector2d>& ideal) const;

  RenderGeneratorSettings settings_;
  LinePattern pattern_;
  render::PinholeIntrinsics projector_;
  render::PinholeIntrinsics depth_intrinsics_;        // line-pattern occlusion map
  render::PinholeIntrinsics depth_check_intrinsics_;  // textured depth-range map
  render::PinholeIntrinsics texture_intrinsics_;      // textured colour pass (textured_render_scale)
  projection_planar::FailSafePolicy policy_;
  std::unique_ptr<render::Renderer> renderer_;
  cv::Mat depth_;
  bool precompensate_ = false;
  planar_pose::CameraInfo lens_;
  cv::Mat ideal_;        // textured colour pass when it is not the output frame itself
  cv::Mat map1_, map2_;  // physical projector pixel -> pixel of ideal_ (fixed point)
};

/// Pinhole part of a camera_info (K and size) with the given clip distances.
render::PinholeIntrinsics pinhole_from_camera_info(const planar_pose::CameraInfo& info, double near_m, double far_m);

}  // namespace mpar::projection_render
