// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/renderer/renderer.hpp>
#include <mpar/sim_rig/noise.hpp>
#include <mpar/sim_rig/rig.hpp>
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>
#include <mpar/sim_rig/trajectory.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <random>

namespace mpar::sim_rig {

struct SimRigOptions {
  render::RendererSettings renderer;
  bool render_depth = true;  ///< false skips the depth camera (depth outputs stay empty)
};

/// Wall-clock cost of the stages of one step, in milliseconds.
struct SimStepTimings {
  double rgb_render_ms = 0.0;  ///< shadow map (if the projector moved) + colour pass + read-back
  double rgb_noise_ms = 0.0;
  double depth_render_ms = 0.0;
  double depth_noise_ms = 0.0;
  double points_ms = 0.0;
  double total_ms = 0.0;
};

/// Everything one simulation step produces; plain data for conversion to messages.
struct SimFrame {
  std::uint64_t index = 0;   ///< 0 for the first step
  double stamp_s = 0.0;      ///< the simulation time passed to step()
  cv::Mat image_bgr;         ///< RGB camera, CV_8UC3 BGR, true intrinsics, noise applied
  cv::Mat depth_m;           ///< depth camera z in metres, CV_32F, NaN = no return, noise applied
  cv::Mat depth_points_xyz;  ///< organized CV_32FC3 (x, y, z float32) in depth optical frame, NaN = no return
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();     ///< true
  Eigen::Isometry3d T_world_depth = Eigen::Isometry3d::Identity();      ///< true
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();  ///< true
  render::PinholeIntrinsics projector_intrinsics_true;                  ///< in effect this step (focal change applied)
  double projector_distance_m = 0.0;  ///< along the projector's principal ray to the scene; NaN if none
  SimStepTimings timings;
};

/// The simulated camera–projector–depth rig: renders the scene lit by the latest projector frame
/// (closed loop) with the true calibration, applies noise, and keeps the ground truth.
/// Deterministic: the same scene, rig (seed), projector frames and step times give bit-identical
/// outputs on the same build. Not thread-safe; call from one thread.
/// A frame's images are recycled by a later step() only after the caller has released every
/// copy of that frame (cv::Mat reference counting), so held frames are never overwritten.
class SimRig {
 public:
  /// Throws std::invalid_argument if scene or rig violate their rules, std::runtime_error if the
  /// renderer or a mesh file fails.
  SimRig(SceneDescription scene, RigDescription rig, const SimRigOptions& options = {});
  ~SimRig();
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  /// Loads and validates both files (see load_scene, load_rig).
  static std::unique_ptr<SimRig> from_files(const std::string& scene_file, const std::string& rig_file,
                                            const SimRigOptions& options = {});

  /// The frame the projector shows from now on. Must be CV_8UC3 of the projector's resolution;
  /// throws std::invalid_argument otherwise. Until the first call the projector shows black.
  /// The rig's lighting.projector_gamma is applied to it before it lights the scene.
  void set_projector_image(const cv::Mat& image_bgr);

  /// Advances to time t_s (seconds) and renders all sensors.
  SimFrame step(double t_s);

  /// Ground truth: the world point that projector pixel `uv` lights in `frame` (true pose and
  /// true intrinsics of that step), or nullopt if the ray leaves the scene.
  std::optional<Eigen::Vector3d> projector_pixel_to_world(const Eigen::Vector2d& uv, const SimFrame& frame) const;

  /// True rig poses at time t_s without rendering.
  void true_poses(double t_s, Eigen::Isometry3d& T_world_camera, Eigen::Isometry3d& T_world_depth,
                  Eigen::Isometry3d& T_world_projector) const;

  const SceneDescription& scene() const { return scene_; }
  const RigDescription& rig() const { return rig_; }
  const RayCaster& ray_caster() const { return caster_; }
  const Trajectory& trajectory() const { return trajectory_; }
  std::map<int, TagCorners> tag_map() const { return sim_rig::tag_map(scene_); }
  std::string renderer_description() const { return renderer_->backend_description(); }

 private:
  SceneDescription scene_;
  RigDescription rig_;
  SimRigOptions options_;
  RayCaster caster_;
  Trajectory trajectory_;
  std::unique_ptr<render::Renderer> renderer_;
  NoiseTable noise_table_;
  std::mt19937 rng_;
  std::uint64_t next_index_ = 0;
  // Output buffers recycled once the caller has dropped the frame that used them.
  cv::Mat image_pool_, depth_pool_, points_pool_;
  // lighting.projector_gamma as a 256-entry table (empty when the gamma is 1) and its output.
  cv::Mat gamma_lut_, gamma_frame_;
};

}  // namespace mpar::sim_rig
