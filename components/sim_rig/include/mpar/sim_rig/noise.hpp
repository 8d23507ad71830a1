// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/rig.hpp>

#include <algorithm>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <random>
#include <vector>

namespace mpar::sim_rig {

/// Unit Gaussian samples drawn once from std::mt19937(seed). Per frame a random start offset
/// (from the caller's mt19937) selects a contiguous window: per-pixel samples are independent
/// across frames and pixels, at the cost of a memory read instead of a Gaussian draw (drawing
/// 2.8 M normals per 720p frame takes ~20 ms; reading them ~1 ms).
class NoiseTable {
 public:
  explicit NoiseTable(std::uint32_t seed, int log2_size = 22);
  /// Start offset for one frame.
  std::uint32_t draw_offset(std::mt19937& rng) const { return static_cast<std::uint32_t>(rng()) & mask_; }
  float at(std::uint32_t i) const { return samples_[i & mask_]; }
  /// Calls fn(first_index, samples, count) over contiguous runs covering indices
  /// [offset, offset + n) modulo the table size, so callers can loop without wrap-around checks.
  template <typename Fn>
  void for_each_run(std::uint32_t offset, std::size_t n, Fn&& fn) const {
    std::size_t done = 0;
    while (done < n) {
      const std::size_t start = (offset + done) & mask_;
      const std::size_t count = std::min(n - done, samples_.size() - start);
      fn(done, samples_.data() + start, count);
      done += count;
    }
  }
  std::size_t size() const { return samples_.size(); }

 private:
  std::vector<float> samples_;
  std::uint32_t mask_;
};

/// Blur (Gaussian, sigma in px) then additive Gaussian noise (sigma in grey levels), rounded and
/// saturated; in place on a CV_8UC3 image. Exposure is applied by the renderer, not here.
void apply_image_noise(cv::Mat& bgr, const ImageNoise& noise, const NoiseTable& table, std::mt19937& rng);

/// z += N(0, sigma_a + sigma_b z²) on valid (finite, > 0) pixels of a CV_32F depth image; results
/// outside [near_m, far_m] become NaN (no return). NaN pixels stay NaN.
void apply_depth_noise(cv::Mat& depth_m, const DepthNoise& noise, double near_m, double far_m, const NoiseTable& table,
                       std::mt19937& rng);

/// Organized point cloud (CV_32FC3: x, y, z in the depth optical frame) from metric z with the
/// pinhole model; NaN where depth is NaN.
cv::Mat depth_to_points(const cv::Mat& depth_m, const render::PinholeIntrinsics& K);
/// As above, writing into `points` (reallocated only if its size or type differs).
void depth_to_points(const cv::Mat& depth_m, const render::PinholeIntrinsics& K, cv::Mat& points);

}  // namespace mpar::sim_rig
