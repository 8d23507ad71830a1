// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/noise.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

namespace mpar::sim_rig {

NoiseTable::NoiseTable(std::uint32_t seed, int log2_size)
    : samples_(std::size_t{1} << log2_size), mask_(static_cast<std::uint32_t>((std::size_t{1} << log2_size) - 1)) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0.0F, 1.0F);
  for (float& s : samples_) s = normal(rng);
}

void apply_image_noise(cv::Mat& bgr, const ImageNoise& noise, const NoiseTable& table, std::mt19937& rng) {
  CV_Assert(bgr.type() == CV_8UC3 && bgr.isContinuous());
  if (noise.blur_sigma_px > 0.0) cv::GaussianBlur(bgr, bgr, cv::Size(0, 0), noise.blur_sigma_px);
  const std::uint32_t offset = table.draw_offset(rng);
  if (noise.gaussian_sigma <= 0.0) return;
  // OpenCV's vectorized conversions in small chunks (no frame-sized temporaries: fresh pages are
  // expensive here): v = round(p + sigma * n), saturated to [0, 255].
  constexpr int kChunk = 8192;
  cv::Mat scratch(1, kChunk, CV_32F);
  table.for_each_run(offset, bgr.total() * 3, [&](std::size_t first, const float* samples, std::size_t count) {
    for (std::size_t done = 0; done < count; done += kChunk) {
      const int len = static_cast<int>(std::min<std::size_t>(kChunk, count - done));
      cv::Mat pixels(1, len, CV_8U, bgr.data + first + done);
      const cv::Mat n(1, len, CV_32F, const_cast<float*>(samples + done));
      cv::Mat f = scratch.colRange(0, len);
      pixels.convertTo(f, CV_32F);
      cv::scaleAdd(n, noise.gaussian_sigma, f, f);
      f.convertTo(pixels, CV_8U);
    }
  });
}

void apply_depth_noise(cv::Mat& depth_m, const DepthNoise& noise, double near_m, double far_m, const NoiseTable& table,
                       std::mt19937& rng) {
  CV_Assert(depth_m.type() == CV_32F && depth_m.isContinuous());
  const std::uint32_t offset = table.draw_offset(rng);
  const auto a = static_cast<float>(noise.sigma_a_m);
  const auto b = static_cast<float>(noise.sigma_b_per_m);
  const auto lo = static_cast<float>(near_m);
  const auto hi = static_cast<float>(far_m);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  table.for_each_run(offset, depth_m.total(), [&](std::size_t first, const float* samples, std::size_t count) {
    float* z = depth_m.ptr<float>() + first;
    for (std::size_t i = 0; i < count; ++i) {
      // NaN (no return) fails both comparisons and stays NaN.
      const float noisy = z[i] + (a + b * z[i] * z[i]) * samples[i];
      z[i] = (noisy >= lo && noisy <= hi) ? noisy : nan;
    }
  });
}

cv::Mat depth_to_points(const cv::Mat& depth_m, const render::PinholeIntrinsics& K) {
  cv::Mat points;
  depth_to_points(depth_m, K, points);
  return points;
}

void depth_to_points(const cv::Mat& depth_m, const render::PinholeIntrinsics& K, cv::Mat& points) {
  CV_Assert(depth_m.type() == CV_32F);
  points.create(depth_m.rows, depth_m.cols, CV_32FC3);
  const auto inv_fx = static_cast<float>(1.0 / K.fx);
  const auto inv_fy = static_cast<float>(1.0 / K.fy);
  const auto cx = static_cast<float>(K.cx);
  const auto cy = static_cast<float>(K.cy);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    auto* out = points.ptr<cv::Vec3f>(v);
    const float y_over_z = (static_cast<float>(v) - cy) * inv_fy;
    for (int u = 0; u < depth_m.cols; ++u) {
      const float x_over_z = (static_cast<float>(u) - cx) * inv_fx;
      out[u] = cv::Vec3f(x_over_z * z[u], y_over_z * z[u], z[u]);  // NaN z gives NaN x, y
    }
  }
}

}  // namespace mpar::sim_rig
