// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/renderer/renderer.hpp>
#include <mpar/sim_rig/noise.hpp>
#include <mpar/sim_rig/rig.hpp>
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>
#include <mpar/sim_rig/timing.hpp>
#include <mpar/sim_rig/trajectory.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <vector>

namespace mpar::sim_rig {

struct SimRigOptions {
  render::RendererSettings renderer;
  bool render_depth = true;  ///< false skips the depth camera (depth outputs stay empty)
  /// Exposure (motion blur: sub-frames averaged) and transfer delay of the RGB camera. The depth
  /// camera is rendered once, at the stamp.
  CameraTiming camera;
  /// Refresh quantisation and display lag of the frames given to submit_projector_image().
  ProjectorTiming projector;
};

/// Wall-clock cost of the stages of one step, in milliseconds.
struct SimStepTimings {
  double rgb_render_ms = 0.0;  ///< all sub-frames: uploads, shadow maps, colour passes, read-backs, averaging
  double rgb_noise_ms = 0.0;
  double depth_render_ms = 0.0;
  double depth_noise_ms = 0.0;
  double points_ms = 0.0;
  double total_ms = 0.0;
};

/// Everything one simulation step produces; plain data for conversion to messages.
struct SimFrame {
  std::uint64_t index = 0;  ///< 0 for the first step
  double stamp_s = 0.0;     ///< the simulation time passed to step(): the middle of the exposure
  /// When the camera delivers the frame: stamp + exposure / 2 + transfer delay.
  double available_s = 0.0;
  std::vector<double> sample_times_s;  ///< the sub-frames' times (one: the stamp)
  /// The submitted projector frame on the wall at each sample time (nullopt: the frame of
  /// set_projector_image(), black if none).
  std::vector<std::optional<std::uint64_t>> shown_keys;
  cv::Mat image_bgr;         ///< RGB camera, CV_8UC3 BGR, true intrinsics, noise applied
  cv::Mat depth_m;           ///< depth camera z in metres, CV_32F, NaN = no return, noise applied
  cv::Mat depth_points_xyz;  ///< organized CV_32FC3 (x, y, z float32) in depth optical frame, NaN = no return
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();     ///< true, at the stamp
  Eigen::Isometry3d T_world_depth = Eigen::Isometry3d::Identity();      ///< true, at the stamp
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();  ///< true, at the stamp
  render::PinholeIntrinsics projector_intrinsics_true;  ///< in effect at the stamp (focal change applied)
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

  /// The frame the projector shows from now on, at every time (no refresh, no lag): forgets the
  /// submitted frames. Must be CV_8UC3 of the projector's resolution; throws
  /// std::invalid_argument otherwise. Until the first call the projector shows black. The rig's
  /// lighting.projector_gamma is applied to it before it lights the scene. The pixels are copied.
  void set_projector_image(const cv::Mat& image_bgr);

  /// A frame the projector received at `published_s`: on the wall from the next refresh boundary
  /// plus the display lag (SimRigOptions::projector, ProjectorTimeline) until the next submitted
  /// frame's; before the first one is shown, the frame of set_projector_image() (black if none).
  /// `key` names it in SimFrame::shown_keys and take_shown(). The pixels are copied. Throws
  /// std::invalid_argument for a wrong image or a published_s earlier than the last one.
  SubmitResult submit_projector_image(std::uint64_t key, const cv::Mat& image_bgr, double published_s);

  /// The submitted frames' intervals on the wall that ended at or before `now_s`, oldest first,
  /// each returned once.
  std::vector<ShownInterval> take_shown(double now_s) { return timeline_.take_finished(now_s); }
  const ProjectorTimeline& projector_timeline() const { return timeline_; }
  const SimRigOptions& options() const { return options_; }

  /// Advances to time t_s (seconds, the middle of the exposure) and renders all sensors: the RGB
  /// image is the mean of CameraTiming::exposure_samples renders at exposure_sample_times_s(),
  /// each with the true poses and the projector frame on the wall at its time, then the noise.
  /// With submitted frames, steps must not go back more than the last step's exposure start
  /// (older projector images are released): std::logic_error otherwise.
  SimFrame step(double t_s);

  /// Ground truth: the world point that projector pixel `uv` lights in `frame` (true pose and
  /// true intrinsics of that step), or nullopt if the ray leaves the scene.
  std::optional<Eigen::Vector3d> projector_pixel_to_world(const Eigen::Vector2d& uv, const SimFrame& frame) const;

  /// True rig poses at time t_s without rendering.
  void true_poses(double t_s, Eigen::Isometry3d& T_world_camera, Eigen::Isometry3d& T_world_depth,
                  Eigen::Isometry3d& T_world_projector) const;
  /// True projector intrinsics in effect at time t_s (focal change with distance applied);
  /// `distance_m` (if given) gets the distance along the principal ray, NaN if it leaves the scene.
  render::PinholeIntrinsics true_projector_intrinsics(double t_s, double* distance_m = nullptr) const;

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
  // lighting.projector_gamma as a 256-entry table (empty when the gamma is 1).
  cv::Mat gamma_lut_;
  // Projector frames as they light the scene (gamma applied): the set_projector_image() one
  // (empty: black) and the submitted ones still needed, by key; released buffers are reused.
  cv::Mat base_image_;
  std::map<std::uint64_t, cv::Mat> submitted_images_;
  std::vector<cv::Mat> free_images_;
  ProjectorTimeline timeline_;
  // What the renderer's projector texture holds: nullopt the base image; `uploaded_` false: unknown.
  std::optional<std::uint64_t> uploaded_key_;
  bool uploaded_ = false;
  double render_horizon_s_;  // the last step's first sample time: older submitted frames are released
  cv::Mat sub_frame_, accumulator_;

  void check_projector_image(const cv::Mat& image_bgr) const;
  render::PinholeIntrinsics projector_intrinsics_at(const Eigen::Isometry3d& T_world_projector,
                                                    double* distance_m) const;
  cv::Mat lit_copy(const cv::Mat& image_bgr);  // gamma applied, into a reused buffer
  void show(const std::optional<std::uint64_t>& key);
  void release_unneeded_images();
};

}  // namespace mpar::sim_rig
