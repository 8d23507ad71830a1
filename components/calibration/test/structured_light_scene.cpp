// SPDX-License-Identifier: Apache-2.0
#include "structured_light_scene.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <utility>

#include <opencv2/imgproc.hpp>

namespace mpar::calibration::testing {

cv::Mat render_camera_frame(const SceneSettings& scene, const cv::Mat& projector_image, cv::RNG& rng) {
  // Gamma acts per projector pixel, before the optics spread the light. The Gray code's binary
  // images pass it unchanged (0 and 1 are fixed points); it is here so a grey pattern would not.
  cv::Mat light;
  projector_image.convertTo(light, CV_32F, 1.0 / 255.0);
  cv::pow(light, scene.projector_gamma, light);

  // Render at `supersample` x the camera resolution and average blocks: the camera pixel integrates
  // the light over its area. Camera coordinate x maps to sub-sample coordinate s x + (s - 1) / 2.
  const double s = scene.supersample;
  const cv::Matx33d to_fine(s, 0.0, (s - 1.0) / 2.0, 0.0, s, (s - 1.0) / 2.0, 0.0, 0.0, 1.0);
  const cv::Size fine_size(scene.camera_size.width * scene.supersample, scene.camera_size.height * scene.supersample);
  cv::Mat fine;
  cv::warpPerspective(light, fine, cv::Mat(to_fine * scene.projector_to_camera), fine_size, cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat lit;
  cv::resize(fine, lit, scene.camera_size, 0.0, 0.0, cv::INTER_AREA);
  if (scene.shadow.area() > 0) lit(scene.shadow & cv::Rect(cv::Point(0, 0), scene.camera_size)).setTo(0.0);

  cv::Mat grey = lit * scene.projector_gain_grey + scene.ambient_grey;
  for (int c = 0; c < grey.cols; ++c) {
    const double t = grey.cols > 1 ? static_cast<double>(c) / (grey.cols - 1) : 0.0;
    cv::Mat column = grey.col(c);
    column *= scene.albedo_left + t * (scene.albedo_right - scene.albedo_left);
  }
  if (scene.blur_sigma_px > 0.0) cv::GaussianBlur(grey, grey, cv::Size(0, 0), scene.blur_sigma_px);
  cv::Mat noise(grey.size(), CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, scene.noise_sigma_grey);
  grey += noise;
  cv::Mat out;
  grey.convertTo(out, CV_8U);  // rounds and saturates like an 8-bit sensor
  return out;
}

std::vector<cv::Mat> render_sequence(const SceneSettings& scene, const std::vector<cv::Mat>& patterns) {
  cv::RNG rng(scene.seed);
  std::vector<cv::Mat> frames;
  for (const auto& p : patterns) frames.push_back(render_camera_frame(scene, p, rng));
  return frames;
}

namespace {
cv::Point2d map(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}
}  // namespace

cv::Point2d camera_to_projector(const SceneSettings& scene, cv::Point2d camera_px) {
  return map(scene.projector_to_camera.inv(), camera_px);
}

cv::Point2d projector_to_camera(const SceneSettings& scene, cv::Point2d projector_px) {
  return map(scene.projector_to_camera, projector_px);
}

const StandardScene& standard_scene() {
  static const StandardScene scene = [] {
    StandardScene s;
    s.gray.width_px = 320;
    s.gray.height_px = 200;
    // The projector's outer pixel edges land on a quadrilateral turned by 5 deg with a keystone:
    // about 1.1 camera px per projector px. (Aligned with the camera at exactly 1:1, every pixel
    // of a window would see the same phase of the projector grid and the integer decodes would not
    // average out: a real rig is never aligned like that.)
    const cv::Point2f projector_corners[4] = {{-0.5f, -0.5f}, {319.5f, -0.5f}, {319.5f, 199.5f}, {-0.5f, 199.5f}};
    const cv::Point2f camera_corners[4] = {{31.8f, 14.1f}, {387.7f, 58.7f}, {369.3f, 268.5f}, {11.1f, 250.6f}};
    s.scene.projector_to_camera = cv::Matx33d(cv::getPerspectiveTransform(projector_corners, camera_corners));
    s.scene.shadow = cv::Rect(230, 120, 50, 50);
    s.frames = render_sequence(s.scene, gray_code_patterns(s.gray));
    s.decode = decode_gray_code(s.gray, s.frames);
    return s;
  }();
  return scene;
}

namespace {

// The frames of the full sequence (skipped_low_bits 0) that the sequence without the lowest
// `skip` bits consists of: white, black, the column bits down to bit `skip`, the row bits likewise.
std::vector<cv::Mat> without_low_bits(const GrayCodeSettings& full, const std::vector<cv::Mat>& frames, int skip) {
  const int column_bits = gray_code_column_bits(full);
  const int row_bits = gray_code_row_bits(full);
  std::vector<cv::Mat> out = {frames[0], frames[1]};
  for (int k = 0; k < column_bits - skip; ++k) {
    out.push_back(frames[static_cast<std::size_t>(2 + 2 * k)]);
    out.push_back(frames[static_cast<std::size_t>(3 + 2 * k)]);
  }
  for (int k = 0; k < row_bits - skip; ++k) {
    out.push_back(frames[static_cast<std::size_t>(2 + 2 * column_bits + 2 * k)]);
    out.push_back(frames[static_cast<std::size_t>(3 + 2 * column_bits + 2 * k)]);
  }
  return out;
}

}  // namespace

const StandardScene& coarse_scene(int skipped_low_bits, double blur_sigma_px) {
  // The full sequence is rendered once per blur; a coarser one is a subset of its frames (the
  // patterns are the same images), so every skipped_low_bits sees the same camera frames.
  static std::map<double, std::unique_ptr<StandardScene>> full_scenes;
  static std::map<std::pair<int, double>, std::unique_ptr<StandardScene>> scenes;
  auto& full = full_scenes[blur_sigma_px];
  if (!full) {
    full = std::make_unique<StandardScene>();
    StandardScene& s = *full;
    s.gray.width_px = 960;
    s.gray.height_px = 600;
    // ~370 x 245 camera px for 960 x 600 projector px: 2.6 and 2.45 projector px per camera px,
    // turned by ~3.5 deg with a keystone (not aligned with the camera grid, like a real rig).
    const cv::Point2f projector_corners[4] = {{-0.5f, -0.5f}, {959.5f, -0.5f}, {959.5f, 599.5f}, {-0.5f, 599.5f}};
    const cv::Point2f camera_corners[4] = {{22.3f, 18.9f}, {392.1f, 41.7f}, {379.6f, 280.2f}, {9.4f, 262.8f}};
    s.scene.projector_to_camera = cv::Matx33d(cv::getPerspectiveTransform(projector_corners, camera_corners));
    s.scene.shadow = cv::Rect(240, 130, 40, 40);
    s.scene.blur_sigma_px = blur_sigma_px;
    s.scene.noise_sigma_grey = 2.0;
    s.scene.ambient_grey = 60.0;
    s.scene.supersample = 6;  // 0.43 projector px per sub-sample: the finest stripes are integrated
    s.frames = render_sequence(s.scene, gray_code_patterns(s.gray));
  }
  auto& slot = scenes[{skipped_low_bits, blur_sigma_px}];
  if (!slot) {
    slot = std::make_unique<StandardScene>();
    StandardScene& s = *slot;
    s.scene = full->scene;
    s.gray = full->gray;
    s.gray.skipped_low_bits = skipped_low_bits;
    s.frames = without_low_bits(full->gray, full->frames, skipped_low_bits);
    s.decode = decode_gray_code(s.gray, s.frames);
  }
  return *slot;
}

bool fully_lit(const StandardScene& s, cv::Point2d camera_px, double margin_px, int shadow_margin_px) {
  const cv::Point2d p = camera_to_projector(s.scene, camera_px);
  const bool inside = p.x >= -0.5 + margin_px && p.x <= s.gray.width_px - 0.5 - margin_px && p.y >= -0.5 + margin_px &&
                      p.y <= s.gray.height_px - 0.5 - margin_px;
  const cv::Rect shadow(s.scene.shadow.x - shadow_margin_px, s.scene.shadow.y - shadow_margin_px,
                        s.scene.shadow.width + 2 * shadow_margin_px, s.scene.shadow.height + 2 * shadow_margin_px);
  const bool shaded = camera_px.x >= shadow.x && camera_px.x < shadow.x + shadow.width && camera_px.y >= shadow.y &&
                      camera_px.y < shadow.y + shadow.height;
  return inside && !shaded;
}

}  // namespace mpar::calibration::testing
