// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/sim_rig.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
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
      rng_(rig_.seed),
      // Metadata only (a few hundred entries): long enough for any delay the node models.
      timeline_(options.projector, 5.0),
      render_horizon_s_(-std::numeric_limits<double>::infinity()) {
  if (!(options.camera.exposure_s >= 0.0) || !std::isfinite(options.camera.exposure_s) ||
      options.camera.exposure_samples < 1 || !(options.camera.transfer_delay_s >= 0.0))
    throw std::invalid_argument(
        "sim_rig: camera timing needs exposure_s >= 0, exposure_samples >= 1, "
        "transfer_delay_s >= 0 (got " +
        std::to_string(options.camera.exposure_s) + ", " + std::to_string(options.camera.exposure_samples) + ", " +
        std::to_string(options.camera.transfer_delay_s) + ")");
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

void SimRig::check_projector_image(const cv::Mat& image_bgr) const {
  const auto& k = rig_.truth.projector;
  if (image_bgr.type() != CV_8UC3 || image_bgr.cols != k.width || image_bgr.rows != k.height) {
    throw std::invalid_argument("sim_rig: projector image must be CV_8UC3 " + std::to_string(k.width) + "x" +
                                std::to_string(k.height) + " (got " + std::to_string(image_bgr.cols) + "x" +
                                std::to_string(image_bgr.rows) + ", type " + std::to_string(image_bgr.type()) + ")");
  }
}

cv::Mat SimRig::lit_copy(const cv::Mat& image_bgr) {
  cv::Mat out;
  // A released buffer nobody else holds: fresh 6 MB pages cost more than the copy.
  while (!free_images_.empty() && out.empty()) {
    if (free_images_.back().u != nullptr && free_images_.back().u->refcount == 1) out = free_images_.back();
    free_images_.pop_back();
  }
  if (gamma_lut_.empty())
    image_bgr.copyTo(out);
  else
    cv::LUT(image_bgr, gamma_lut_, out);
  return out;
}

void SimRig::set_projector_image(const cv::Mat& image_bgr) {
  check_projector_image(image_bgr);
  if (!base_image_.empty()) free_images_.push_back(base_image_);
  base_image_ = lit_copy(image_bgr);
  timeline_.clear();
  for (auto& [key, image] : submitted_images_) free_images_.push_back(image);
  submitted_images_.clear();
  // Upload now, as before the time model: the cost stays where callers measured it.
  renderer_->set_projector_image(base_image_);
  uploaded_key_ = std::nullopt;
  uploaded_ = true;
}

SubmitResult SimRig::submit_projector_image(std::uint64_t key, const cv::Mat& image_bgr, double published_s) {
  check_projector_image(image_bgr);
  const SubmitResult r = timeline_.submit(key, published_s);
  if (r.replaced_key && *r.replaced_key != key) {
    const auto it = submitted_images_.find(*r.replaced_key);
    if (it != submitted_images_.end()) {
      free_images_.push_back(it->second);
      submitted_images_.erase(it);
    }
  }
  auto& slot = submitted_images_[key];
  if (!slot.empty()) free_images_.push_back(slot);
  slot = lit_copy(image_bgr);
  if (uploaded_ && uploaded_key_ == key) uploaded_ = false;  // same key, new pixels
  release_unneeded_images();
  return r;
}

void SimRig::release_unneeded_images() {
  const std::vector<std::uint64_t> needed = timeline_.keys_from(render_horizon_s_);
  for (auto it = submitted_images_.begin(); it != submitted_images_.end();) {
    if (std::find(needed.begin(), needed.end(), it->first) == needed.end()) {
      free_images_.push_back(it->second);
      if (uploaded_ && uploaded_key_ == it->first) uploaded_ = false;
      it = submitted_images_.erase(it);
    } else {
      ++it;
    }
  }
  // Buffers still held by a caller are dropped here, not recycled.
  while (free_images_.size() > 4) free_images_.erase(free_images_.begin());
}

void SimRig::show(const std::optional<std::uint64_t>& key) {
  if (uploaded_ && uploaded_key_ == key) return;
  if (!key) {
    if (base_image_.empty()) {
      const auto& k = rig_.truth.projector;
      base_image_ = cv::Mat(k.height, k.width, CV_8UC3, cv::Scalar::all(0));
    }
    renderer_->set_projector_image(base_image_);
  } else {
    const auto it = submitted_images_.find(*key);
    if (it == submitted_images_.end())
      throw std::logic_error("sim_rig: projector frame " + std::to_string(*key) +
                             " was released: a step went back before the last step's exposure start");
    renderer_->set_projector_image(it->second);
  }
  uploaded_key_ = key;
  uploaded_ = true;
}

void SimRig::true_poses(double t_s, Eigen::Isometry3d& T_world_camera, Eigen::Isometry3d& T_world_depth,
                        Eigen::Isometry3d& T_world_projector) const {
  T_world_camera = T_world_camera_of_anchor(rig_, trajectory_.T_world_anchor(t_s));
  T_world_projector = T_world_camera * rig_.truth.T_camera_projector;
  T_world_depth = T_world_camera * rig_.truth.T_camera_depth;
}

render::PinholeIntrinsics SimRig::true_projector_intrinsics(double t_s, double* distance_m) const {
  Eigen::Isometry3d T_wc, T_wd, T_wp;
  true_poses(t_s, T_wc, T_wd, T_wp);
  return projector_intrinsics_at(T_wp, distance_m);
}

render::PinholeIntrinsics SimRig::projector_intrinsics_at(const Eigen::Isometry3d& T_world_projector,
                                                          double* distance_m) const {
  render::PinholeIntrinsics k = rig_.truth.projector;
  const Eigen::Vector3d axis = T_world_projector.linear() * render::pixel_ray(k, {k.cx, k.cy});
  const auto hit = caster_.cast(T_world_projector.translation(), axis);
  if (distance_m != nullptr) *distance_m = hit ? hit->distance_m : std::numeric_limits<double>::quiet_NaN();
  const ProjectorFocalChange& fc = rig_.projector_focal_change;
  if (fc.enabled && hit) {
    const double scale = 1.0 + fc.relative_change_per_m * (hit->distance_m - fc.reference_distance_m);
    k.fx *= scale;
    k.fy *= scale;
  }
  return k;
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
  const CameraTiming& camera = options_.camera;
  f.available_s = t_s + 0.5 * camera.exposure_s + camera.transfer_delay_s;
  f.sample_times_s = exposure_sample_times_s(t_s, camera);
  true_poses(t_s, f.T_world_camera, f.T_world_depth, f.T_world_projector);
  f.projector_intrinsics_true = projector_intrinsics_at(f.T_world_projector, &f.projector_distance_m);

  render::Lighting light;
  light.ambient = rig_.lighting.ambient;
  light.projector_brightness = rig_.lighting.projector_brightness;
  light.exposure = rig_.image_noise.exposure;
  auto t0 = clock::now();
  cv::Mat& image = recycled(image_pool_);
  const std::size_t n = f.sample_times_s.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double ts = f.sample_times_s[i];
    Eigen::Isometry3d T_wc = f.T_world_camera, T_wd, T_wp = f.T_world_projector;
    render::PinholeIntrinsics kp = f.projector_intrinsics_true;
    if (ts != t_s) {
      true_poses(ts, T_wc, T_wd, T_wp);
      kp = projector_intrinsics_at(T_wp, nullptr);
    }
    f.shown_keys.push_back(timeline_.shown_at(ts));
    show(f.shown_keys.back());
    renderer_->set_projector_pose(kp, T_wp.inverse());
    if (n == 1) {
      renderer_->render_into(rig_.truth.rgb_camera, T_wc.inverse(), light, &image, nullptr);
      break;
    }
    // The sensor integrates over the exposure: the mean of the sub-frames (float sum, one rounding).
    renderer_->render_into(rig_.truth.rgb_camera, T_wc.inverse(), light, &sub_frame_, nullptr);
    if (i == 0)
      sub_frame_.convertTo(accumulator_, CV_32FC3);
    else
      cv::add(accumulator_, sub_frame_, accumulator_, cv::noArray(), CV_32FC3);
  }
  if (n > 1) accumulator_.convertTo(image, CV_8UC3, 1.0 / static_cast<double>(n));
  f.image_bgr = image;
  render_horizon_s_ = f.sample_times_s.front();
  release_unneeded_images();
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
