// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/renderer/camera_model.hpp>
#include <mpar/renderer/gl_context.hpp>
#include <mpar/renderer/mesh.hpp>

#include <mpar/params/param_table.hpp>

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace mpar::render {

/// How the renderer is set up (all read at construction; renderer_parameters() has the rules).
struct RendererSettings {
  int llvmpipe_threads = 2;  ///< LP_NUM_THREADS for the first context; 0 = leave environment
  /// Anisotropic filtering of mesh textures (1 = off). 4 makes llvmpipe filter printed targets
  /// noticeably better (checkerboard corners 0.12 -> 0.08 px); costs ~2x only on textured pixels.
  int max_anisotropy = 4;
  bool projector_mipmaps = false;  ///< mipmap the projector frame (less aliasing, ~5 ms per 1080p frame)
  /// Sample the projector frame nearest-neighbour (each projector pixel a uniform square, ~25 %
  /// cheaper colour pass) instead of bilinear. Ignored when projector_mipmaps is set.
  bool projector_nearest = false;
  double shadow_map_scale = 1.0;  ///< shadow map size relative to the projector resolution
  double shadow_bias = 2e-5;      ///< in projector NDC depth [0, 1], on top of a slope offset

  /// Every rule of renderer_parameters() the settings break, each prefixed with `key_prefix`
  /// (e.g. "renderer."), for callers that collect the violations of a larger struct.
  std::vector<std::string> violations(const std::string& key_prefix) const;
  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of RendererSettings (names, rules, docs; none may change while a renderer
/// runs): validate(), a node's renderer.* parameters and the README table come from it.
const params::Table<RendererSettings>& renderer_parameters();

/// Lighting of one render: pixel = clamp(exposure * albedo * (ambient + brightness * lit *
/// projector_rgb), 0, 1) where lit is 0 in the projector's shadow, projector_rgb is the projector
/// frame sampled where the projector's pinhole maps the surface point, and 0 outside its frustum.
struct Lighting {
  double ambient = 0.3;
  double projector_brightness = 1.0;
  double exposure = 1.0;
};

struct RenderOutput {
  cv::Mat colour_bgr;  ///< CV_8UC3, empty if not requested
  cv::Mat depth_m;     ///< CV_32F, z along the optical axis in metres, NaN where nothing was hit
};

/// Offscreen OpenGL renderer of a static scene for pinhole cameras in the OpenCV convention,
/// lit by ambient light and one projector (projective texturing with shadows).
/// Not thread-safe: use one instance from one thread at a time (it makes its context current).
class Renderer {
 public:
  /// Throws std::invalid_argument on bad settings, std::runtime_error if GL setup fails.
  explicit Renderer(const RendererSettings& settings = {}, std::unique_ptr<GlContext> context = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads a static mesh. Throws std::invalid_argument on inconsistent data.
  void add_mesh(const Mesh& mesh);

  /// Sets the projector's intrinsics and pose; the shadow map is re-rendered lazily on change.
  void set_projector_pose(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& T_projector_world);
  /// Sets the projector frame (CV_8UC3 BGR, any size; sampled bilinearly over the frustum).
  void set_projector_image(const cv::Mat& image_bgr);
  /// Switches projector light off (ambient only) or back on.
  void set_projector_enabled(bool enabled);

  /// Renders colour and/or metric depth for a camera with pose T_camera_world.
  RenderOutput render(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& T_camera_world,
                      const Lighting& lighting, bool want_colour, bool want_depth);

  /// Same as render() but writes into caller-owned images (reallocated only when the size or
  /// type differs), so a caller that recycles its buffers avoids fresh pages every frame (page
  /// faults cost ~4 ms per MB on this VM). Null pointers skip that output.
  void render_into(const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& T_camera_world,
                   const Lighting& lighting, cv::Mat* colour_bgr, cv::Mat* depth_m);

  std::string backend_description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpar::render
