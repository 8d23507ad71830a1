// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_render/generator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "frustum.hpp"
#include "mpar/renderer/renderer.hpp"

namespace mpar::projection_render {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Same optical centre and field of view as `k`, at `scale` of its resolution.
render::PinholeIntrinsics scaled(const render::PinholeIntrinsics& k, double scale) {
  render::PinholeIntrinsics s = k;
  s.width = std::max(1, static_cast<int>(std::lround(k.width * scale)));
  s.height = std::max(1, static_cast<int>(std::lround(k.height * scale)));
  const double sx = static_cast<double>(s.width) / k.width;
  const double sy = static_cast<double>(s.height) / k.height;
  s.fx = k.fx * sx;
  s.fy = k.fy * sy;
  s.cx = (k.cx + 0.5) * sx - 0.5;
  s.cy = (k.cy + 0.5) * sy - 0.5;
  return s;
}

// Albedo as seen: ambient 1, no projector light, exposure 1 -> the texture colour itself.
const render::Lighting kUnlit{1.0, 0.0, 1.0};

constexpr int kShift = 4;  // cv drawing with 1/16 px sub-pixel precision
constexpr double kSubPixel = 1 << kShift;

cv::Point fixed_point(const Eigen::Vector2d& uv) {
  return {static_cast<int>(std::lround(uv.x() * kSubPixel)), static_cast<int>(std::lround(uv.y() * kSubPixel))};
}

void widen(RenderStats& stats, double z) {
  stats.min_depth_m = std::isnan(stats.min_depth_m) ? z : std::min(stats.min_depth_m, z);
  stats.max_depth_m = std::isnan(stats.max_depth_m) ? z : std::max(stats.max_depth_m, z);
}

}  // namespace

ProjectionRenderGenerator::ProjectionRenderGenerator(const RenderGeneratorSettings& settings,
                                                     const std::vector<render::Mesh>& model_meshes_world,
                                                     LinePattern pattern, const render::PinholeIntrinsics& projector)
    : settings_(settings), pattern_(std::move(pattern)), projector_(projector), policy_([&] {
        std::vector<std::string> bad = settings.violations("settings.");
        for (const auto& v : projector.violations("projector.")) bad.push_back(v);
        if (model_meshes_world.empty()) bad.push_back("model: no meshes (the model to render or to occlude with)");
        for (std::size_t i = 0; i < model_meshes_world.size(); ++i) {
          const render::Mesh& m = model_meshes_world[i];
          const std::string key = "model[" + std::to_string(i) + "] '" + m.name + "'";
          if (m.indices.empty()) bad.push_back(key + ": no triangles");
          if (std::any_of(m.positions_m.begin(), m.positions_m.end(),
                          [](const Eigen::Vector3f& p) { return !p.allFinite(); })) {
            bad.push_back(key + ": non-finite vertex");
          }
        }
        for (const auto& v : pattern_.violations("pattern.")) bad.push_back(v);
        if (settings.mode == RenderMode::line_pattern && pattern_.empty()) {
          bad.push_back("pattern: line_pattern mode needs at least one point or polyline");
        }
        if (!bad.empty()) {
          std::string text = "projection_render: invalid input:";
          for (const auto& b : bad) text += "\n  " + b;
          throw std::invalid_argument(text);
        }
        return settings.fail_safe;
      }()) {
  depth_intrinsics_ = scaled(projector_, settings_.depth_map_scale);
  depth_check_intrinsics_ = scaled(projector_, 1.0 / settings_.depth_check_stride_px);
  texture_intrinsics_ =
      settings_.textured_render_scale < 1.0 ? scaled(projector_, settings_.textured_render_scale) : projector_;
  renderer_ = std::make_unique<render::Renderer>(settings_.renderer);
  renderer_->set_projector_enabled(false);
  for (const render::Mesh& m : model_meshes_world) renderer_->add_mesh(m);
}

render::PinholeIntrinsics pinhole_from_camera_info(const planar_pose::CameraInfo& info, double near_m, double far_m) {
  info.validate("projector camera_info");
  if (std::abs(info.K(0, 1)) > 1e-9) throw std::invalid_argument("projector camera_info: K: skew is not supported");
  render::PinholeIntrinsics k;
  k.width = info.width_px;
  k.height = info.height_px;
  k.fx = info.K(0, 0);
  k.fy = info.K(1, 1);
  k.cx = info.K(0, 2);
  k.cy = info.K(1, 2);
  k.near_m = near_m;
  k.far_m = far_m;
  return k;
}

ProjectionRenderGenerator::ProjectionRenderGenerator(const RenderGeneratorSettings& settings,
                                                     const std::vector<render::Mesh>& model_meshes_world,
                                                     LinePattern pattern, const planar_pose::CameraInfo& projector_info,
                                                     double near_m, double far_m)
    : ProjectionRenderGenerator(settings, model_meshes_world, std::move(pattern),
                                pinhole_from_camera_info(projector_info, near_m, far_m)) {
  lens_ = projector_info;
  precompensate_ = settings_.precompensate_distortion && lens_.has_distortion();
  if (!precompensate_ || settings_.mode != RenderMode::textured) return;
  // For each physical projector pixel, the ideal pixel whose ray the lens sends it along.
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(static_cast<std::size_t>(projector_.width) * static_cast<std::size_t>(projector_.height));
  for (int y = 0; y < projector_.height; ++y) {
    for (int x = 0; x < projector_.width; ++x) pixels.emplace_back(x, y);
  }
  const auto ideal = planar_pose::undistort_pixels(lens_, pixels);
  // Ideal projector pixels in the pixels of the (possibly reduced) colour pass.
  const double sx = static_cast<double>(texture_intrinsics_.width) / projector_.width;
  const double sy = static_cast<double>(texture_intrinsics_.height) / projector_.height;
  cv::Mat map(projector_.height, projector_.width, CV_32FC2);
  auto it = ideal.begin();
  for (int y = 0; y < projector_.height; ++y) {
    auto* row = map.ptr<cv::Vec2f>(y);
    for (int x = 0; x < projector_.width; ++x, ++it) {
      row[x] =
          cv::Vec2f(static_cast<float>((it->x() + 0.5) * sx - 0.5), static_cast<float>((it->y() + 0.5) * sy - 0.5));
    }
  }
  cv::convertMaps(map, cv::noArray(), map1_, map2_, CV_16SC2);
}

ProjectionRenderGenerator::~ProjectionRenderGenerator() = default;

std::vector<Eigen::Vector2d> ProjectionRenderGenerator::physical_pixels(
    const std::vector<Eigen::Vector2d>& ideal) const {
  return precompensate_ ? planar_pose::distort_pixels(lens_, ideal) : ideal;
}

std::string ProjectionRenderGenerator::backend_description() const { return renderer_->backend_description(); }

GeneratedFrame ProjectionRenderGenerator::generate(const projection_planar::PoseInput& pose, double now_s,
                                                   cv::Mat& frame) {
  const auto start = Clock::now();
  GeneratedFrame out;
  const cv::Size size(projector_.width, projector_.height);
  const auto& fs = settings_.fail_safe;
  auto withhold = [&](const Outcome& why) {
    policy_.render_fallback(frame, size, why.detail);
    out.outcome = why;
    out.stats.total_ms = ms_since(start);
    return out;
  };
  // Pose checks first (the depth range is not known before rendering: pass an accepted one).
  const auto pose_decision = policy_.decide(pose, now_s, fs.min_content_depth_m, fs.max_content_depth_m);
  if (!pose_decision.show_content()) return withhold(pose_decision.outcome);

  const Eigen::Isometry3d T_projector_world = pose.T_world_projector.inverse();
  out.stats.min_depth_m = std::numeric_limits<double>::quiet_NaN();
  out.stats.max_depth_m = std::numeric_limits<double>::quiet_NaN();
  try {
    if (settings_.mode == RenderMode::textured) {
      render_textured(T_projector_world, frame, out.stats);
    } else {
      render_line_pattern(T_projector_world, frame, out.stats);
    }
  } catch (const std::exception& e) {
    return withhold(Outcome::failure(Code::internal_error, std::string("render failed: ") + e.what()));
  }
  out.outcome = pose_decision.outcome;
  if (!std::isnan(out.stats.min_depth_m)) {
    const auto depth_decision = policy_.decide(pose, now_s, out.stats.min_depth_m, out.stats.max_depth_m);
    if (!depth_decision.show_content()) return withhold(depth_decision.outcome);
  }
  out.stats.total_ms = ms_since(start);
  return out;
}

void ProjectionRenderGenerator::update_live_settings(const RenderGeneratorSettings& settings) {
  std::vector<std::string> bad = settings.violations("settings.");
  std::string fixed;
  for (const auto& f : render_parameters()) {
    if (f.change != params::Change::live && f.get(settings) != f.get(settings_))
      fixed += (fixed.empty() ? "" : ", ") + f.name;
  }
  for (const auto& f : render::renderer_parameters()) {
    if (f.get(settings.renderer) != f.get(settings_.renderer))
      fixed += (fixed.empty() ? "" : ", ") + ("renderer." + f.name);
  }
  if (!fixed.empty()) bad.push_back(fixed + ": can only be set at construction");
  params::throw_if_any("projection_render", bad);
  projection_planar::FailSafePolicy policy(settings.fail_safe);
  settings_ = settings;
  policy_ = std::move(policy);
}

void ProjectionRenderGenerator::render_textured(const Eigen::Isometry3d& T_projector_world, cv::Mat& frame,
                                                RenderStats& stats) {
  const auto start = Clock::now();
  const bool reduced = texture_intrinsics_.width != projector_.width || texture_intrinsics_.height != projector_.height;
  renderer_->render_into(texture_intrinsics_, T_projector_world, kUnlit, precompensate_ || reduced ? &ideal_ : &frame,
                         nullptr);
  if (precompensate_) {
    cv::remap(ideal_, frame, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  } else if (reduced) {
    // cv::resize maps pixel centres as scaled() does: (u + 0.5) * s - 0.5.
    cv::resize(ideal_, frame, cv::Size(projector_.width, projector_.height), 0.0, 0.0, cv::INTER_LINEAR);
  }
  if (settings_.textured_depth_check) {
    renderer_->render_into(depth_check_intrinsics_, T_projector_world, kUnlit, nullptr, &depth_);
    for (int v = 0; v < depth_.rows; ++v) {
      const float* row = depth_.ptr<float>(v);
      for (int u = 0; u < depth_.cols; ++u) {
        if (!std::isnan(row[u])) widen(stats, row[u]);
      }
    }
  }
  stats.render_ms = ms_since(start);
}

void ProjectionRenderGenerator::render_line_pattern(const Eigen::Isometry3d& T_projector_world, cv::Mat& frame,
                                                    RenderStats& stats) {
  auto start = Clock::now();
  renderer_->render_into(depth_intrinsics_, T_projector_world, kUnlit, nullptr, &depth_);
  stats.render_ms = ms_since(start);
  start = Clock::now();

  frame.create(projector_.height, projector_.width, CV_8UC3);
  frame.setTo(cv::Scalar::all(0));
  const double sx = static_cast<double>(depth_intrinsics_.width) / projector_.width;
  const double sy = static_cast<double>(depth_intrinsics_.height) / projector_.height;
  const double tolerance = settings_.occlusion_tolerance_m;
  // Depth test at the depth-map pixel nearest to projector pixel uv; no model there = nothing occludes.
  auto visible = [&](const Eigen::Vector2d& uv, double z) {
    const int u = std::clamp(static_cast<int>(std::floor((uv.x() + 0.5) * sx)), 0, depth_.cols - 1);
    const int v = std::clamp(static_cast<int>(std::floor((uv.y() + 0.5) * sy)), 0, depth_.rows - 1);
    const float d = depth_.at<float>(v, u);
    return std::isnan(d) || z <= d + tolerance;
  };
  const int line_type = settings_.anti_aliased ? cv::LINE_AA : cv::LINE_8;
  const double margin = settings_.line_thickness_px + settings_.point_radius_px + 1.0;
  const detail::Frustum frustum(projector_, margin);
  std::vector<cv::Point> pixel_run;

  for (const auto& polyline : pattern_.polylines_world_m) {
    for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
      const Eigen::Vector3d a = T_projector_world * polyline[i];
      const Eigen::Vector3d b = T_projector_world * polyline[i + 1];
      const auto range = frustum.clip(a, b);
      if (!range) {
        ++stats.segments_outside;
        continue;
      }
      const Eigen::Vector3d pa = a + range->first * (b - a);
      const Eigen::Vector3d pb = a + range->second * (b - a);
      const Eigen::Vector2d ua = detail::project_pixel(projector_, pa);
      const Eigen::Vector2d ub = detail::project_pixel(projector_, pb);
      const int n = std::max(1, static_cast<int>(std::ceil((ub - ua).norm() / settings_.sample_step_px)));
      const double inv_za = 1.0 / pa.z();
      const double inv_zb = 1.0 / pb.z();
      // Visible runs of samples; without a lens model a run is drawn as one straight line.
      std::vector<std::vector<Eigen::Vector2d>> runs;
      bool in_run = false;
      for (int k = 0; k <= n; ++k) {
        // Image position is affine along the projected segment; 1/z is too (perspective-correct).
        const double s = static_cast<double>(k) / n;
        const Eigen::Vector2d uv = ua + s * (ub - ua);
        const double z = 1.0 / ((1.0 - s) * inv_za + s * inv_zb);
        if (visible(uv, z)) {
          ++stats.samples_visible;
          widen(stats, z);
          if (!in_run) runs.emplace_back();
          if (!in_run || precompensate_ || runs.back().size() < 2) {
            runs.back().push_back(uv);
          } else {
            runs.back().back() = uv;
          }
          in_run = true;
        } else {
          ++stats.samples_occluded;
          in_run = false;
        }
      }
      for (const auto& run : runs) {
        const auto pixels = physical_pixels(run);
        pixel_run.clear();
        for (const auto& p : pixels) pixel_run.push_back(fixed_point(p));
        if (pixel_run.size() == 1) pixel_run.push_back(pixel_run.front());
        cv::polylines(frame, pixel_run, false, settings_.line_colour_bgr, settings_.line_thickness_px, line_type,
                      kShift);
      }
      const bool any_visible = !runs.empty();
      ++(any_visible ? stats.segments_visible : stats.segments_occluded);
    }
  }

  const double radius = settings_.point_radius_px;
  for (const Eigen::Vector3d& x_world : pattern_.points_world_m) {
    const Eigen::Vector3d p = T_projector_world * x_world;  // eq. 1: K_p [R | t] X_w
    if (p.z() < projector_.near_m || p.z() > projector_.far_m) {
      ++stats.points_outside;
      continue;
    }
    const Eigen::Vector2d uv = detail::project_pixel(projector_, p);
    if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() >= projector_.width - 0.5 || uv.y() >= projector_.height - 0.5) {
      ++stats.points_outside;
      continue;
    }
    if (!visible(uv, p.z())) {
      ++stats.points_occluded;
      continue;
    }
    ++stats.points_visible;
    widen(stats, p.z());
    if (radius > 0.0) {
      cv::circle(frame, fixed_point(precompensate_ ? physical_pixels({uv}).front() : uv),
                 static_cast<int>(std::lround(radius * kSubPixel)), settings_.point_colour_bgr, cv::FILLED, line_type,
                 kShift);
    }
  }
  stats.draw_ms = ms_since(start);
}

}  // namespace mpar::projection_render
