// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/sim_rig.hpp>

#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace mpar::sim_rig {
namespace {

SceneDescription validated(SceneDescription scene) {
  const auto v = scene.violations();
  if (!v.empty()) {
    std::string text =
        "invalid scene '" + scene.name + "'" + (scene.source_file.empty() ? "" : " (" + scene.source_file + ")") + ":";
    for (const auto& s : v) text += "\n  " + s;
    throw std::invalid_argument(text);
  }
  return scene;
}

RigDescription validated(RigDescription rig) {
  const auto v = rig.violations();
  if (!v.empty()) {
    std::string text = "invalid rig" + (rig.source_file.empty() ? std::string() : " (" + rig.source_file + ")") + ":";
    for (const auto& s : v) text += "\n  " + s;
    throw std::invalid_argument(text);
  }
  return rig;
}

// The pooled buffer if nobody else references it any more, else a fresh one (sizes are fixed).
cv::Mat& recycled(cv::Mat& pool) {
  if (pool.u != nullptr && pool.u->refcount > 1) pool = cv::Mat();
  return pool;
}

}  // namespace

SimRig::SimRig(SceneDescription scene, RigDescription rig, const SimRigOptions& options)
    : scene_(validated(std::move(scene))),
      rig_(validated(std::move(rig))),
      options_(options),
      caster_(scene_),
      trajectory_(rig_.trajectory, rig_.seed),
      renderer_(std::make_unique<render::Renderer>(options.renderer)),
      noise_table_(rig_.seed),
      rng_(rig_.seed) {
  for (const render::Mesh& m : build_scene_meshes(scene_)) renderer_->add_mesh(m);
  const double gamma = rig_.lighting.projector_gamma;
  if (gamma != 1.0) {
    gamma_lut_.create(1, 256, CV_8U);
    for (int g = 0; g < 256; ++g) {
      gamma_lut_.at<std::uint8_t>(g) = cv::saturate_cast<std::uint8_t>(255.0 * std::pow(g / 255.0, gamma));
    }
  }
}

SimRig::~SimRig() = default;

std::unique_ptr<SimRig> SimRig::from_files(const std::string& scene_file, const std::string& rig_file,
                                           const SimRigOptions& options) {
  return std::make_unique<SimRig>(load_scene(scene_file), load_rig(rig_file), options);
}

void SimRig::set_projector_image(const cv::Mat& image_bgr) {
  const auto& k = rig_.truth.projector;
  if (image_bgr.type() != CV_8UC3 || image_bgr.cols != k.width || image_bgr.rows != k.height) {
    throw std::invalid_argument("sim_rig: projector image must be CV_8UC3 " + std::to_string(k.width) + "x" +
                                std::to_string(k.height) + " (got " + std::to_string(image_bgr.cols) + "x" +
                                std::to_string(image_bgr.rows) + ", type " + std::to_string(image_bgr.type()) + ")");
  }
  if (gamma_lut_.empty()) {
    renderer_->set_projector_image(image_bgr);
    return;
  }
  cv::LUT(image_bgr, gamma_lut_, gamma_frame_);
  renderer_->set_projector_image(gamma_frame_);
}

void SimRig::true_poses(double t_s, Eigen::Isometry3d& T_world_camera, Eigen::Isometry3d& T_world_depth,
                        Eigen::Isometry3d& T_world_projector) const {
  const Eigen::Isometry3d T_world_anchor = trajectory_.T_world_anchor(t_s);
  T_world_camera = rig_.trajectory.anchor == TrajectoryAnchor::camera
                       ? T_world_anchor
                       : Eigen::Isometry3d(T_world_anchor * rig_.truth.T_camera_projector.inverse());
  T_world_projector = T_world_camera * rig_.truth.T_camera_projector;
  T_world_depth = T_world_camera * rig_.truth.T_camera_depth;
}

SimFrame SimRig::step(double t_s) {
  using clock = std::chrono::steady_clock;
  const auto ms_since = [](clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  };
  const auto t_start = clock::now();
  SimFrame f;
  f.index = next_index_++;
  f.stamp_s = t_s;
  true_poses(t_s, f.T_world_camera, f.T_world_depth, f.T_world_projector);

  f.projector_intrinsics_true = rig_.truth.projector;
  const auto& kp = rig_.truth.projector;
  const Eigen::Vector3d axis = f.T_world_projector.linear() * render::pixel_ray(kp, {kp.cx, kp.cy});
  const auto hit = caster_.cast(f.T_world_projector.translation(), axis);
  f.projector_distance_m = hit ? hit->distance_m : std::numeric_limits<double>::quiet_NaN();
  const ProjectorFocalChange& fc = rig_.projector_focal_change;
  if (fc.enabled && hit) {
    const double scale = 1.0 + fc.relative_change_per_m * (hit->distance_m - fc.reference_distance_m);
    f.projector_intrinsics_true.fx *= scale;
    f.projector_intrinsics_true.fy *= scale;
  }
  renderer_->set_projector_pose(f.projector_intrinsics_true, f.T_world_projector.inverse());

  render::Lighting light;
  light.ambient = rig_.lighting.ambient;
  light.projector_brightness = rig_.lighting.projector_brightness;
  light.exposure = rig_.image_noise.exposure;
  auto t0 = clock::now();
  cv::Mat& image = recycled(image_pool_);
  renderer_->render_into(rig_.truth.rgb_camera, f.T_world_camera.inverse(), light, &image, nullptr);
  f.image_bgr = image;
  f.timings.rgb_render_ms = ms_since(t0);
  t0 = clock::now();
  apply_image_noise(f.image_bgr, rig_.image_noise, noise_table_, rng_);
  f.timings.rgb_noise_ms = ms_since(t0);

  if (options_.render_depth) {
    const auto& kd = rig_.truth.depth_camera;
    t0 = clock::now();
    cv::Mat& depth = recycled(depth_pool_);
    renderer_->render_into(kd, f.T_world_depth.inverse(), light, nullptr, &depth);
    f.depth_m = depth;
    f.timings.depth_render_ms = ms_since(t0);
    t0 = clock::now();
    apply_depth_noise(f.depth_m, rig_.depth_noise, kd.near_m, kd.far_m, noise_table_, rng_);
    f.timings.depth_noise_ms = ms_since(t0);
    t0 = clock::now();
    cv::Mat& points = recycled(points_pool_);
    depth_to_points(f.depth_m, kd, points);
    f.depth_points_xyz = points;
    f.timings.points_ms = ms_since(t0);
  }
  f.timings.total_ms = ms_since(t_start);
  return f;
}

std::optional<Eigen::Vector3d> SimRig::projector_pixel_to_world(const Eigen::Vector2d& uv,
                                                                const SimFrame& frame) const {
  return sim_rig::projector_pixel_to_world(caster_, frame.projector_intrinsics_true, frame.T_world_projector, uv);
}

}  // namespace mpar::sim_rig
