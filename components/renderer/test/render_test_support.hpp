// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/renderer/camera_model.hpp>
#include <mpar/renderer/mesh.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <optional>

namespace mpar::render::test {

inline PinholeIntrinsics rgb_intrinsics() {
  PinholeIntrinsics k;
  k.fx = 912.4;
  k.fy = 911.8;
  k.cx = 639.3;
  k.cy = 361.6;
  k.width = 1280;
  k.height = 720;
  k.near_m = 0.1;
  k.far_m = 10.0;
  return k;
}

inline PinholeIntrinsics depth_intrinsics() {
  PinholeIntrinsics k;
  k.fx = 504.2;
  k.fy = 504.6;
  k.cx = 320.7;
  k.cy = 288.4;
  k.width = 640;
  k.height = 576;
  k.near_m = 0.25;
  k.far_m = 5.0;
  return k;
}

/// White square texture with a dark isotropic Gaussian spot whose centre is the texture centre.
inline cv::Mat gaussian_spot_texture(int size_px, double sigma_px) {
  cv::Mat tex(size_px, size_px, CV_8UC3);
  const double c = 0.5 * size_px - 0.5;
  for (int j = 0; j < size_px; ++j) {
    for (int i = 0; i < size_px; ++i) {
      const double r2 = (i - c) * (i - c) + (j - c) * (j - c);
      const double v = 255.0 * (1.0 - std::exp(-r2 / (2.0 * sigma_px * sigma_px)));
      const auto b = cv::saturate_cast<uchar>(v);
      tex.at<cv::Vec3b>(j, i) = cv::Vec3b(b, b, b);
    }
  }
  return tex;
}

/// Intensity-weighted centroid of "darkness" (background - grey) in a window around `guess`.
/// The background is the window's maximum, so only the mark contributes.
inline std::optional<cv::Point2d> dark_centroid(const cv::Mat& bgr, cv::Point2d guess, int half_window) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  const int x0 = static_cast<int>(std::lround(guess.x)) - half_window;
  const int y0 = static_cast<int>(std::lround(guess.y)) - half_window;
  const cv::Rect roi(x0, y0, 2 * half_window + 1, 2 * half_window + 1);
  if ((roi & cv::Rect(0, 0, grey.cols, grey.rows)) != roi) return std::nullopt;
  double max_value = 0.0;
  cv::minMaxLoc(grey(roi), nullptr, &max_value);
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const double w = max_value - grey.at<uchar>(y, x);
      sw += w;
      sx += w * x;
      sy += w * y;
    }
  }
  if (sw <= 0.0) return std::nullopt;
  return cv::Point2d(sx / sw, sy / sw);
}

/// Intensity-weighted centroid of brightness above `floor` in the whole image.
inline std::optional<cv::Point2d> bright_centroid(const cv::Mat& bgr, double floor) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (int y = 0; y < grey.rows; ++y) {
    for (int x = 0; x < grey.cols; ++x) {
      const double w = grey.at<uchar>(y, x) - floor;
      if (w <= 0.0) continue;
      sw += w;
      sx += w * x;
      sy += w * y;
    }
  }
  if (sw <= 0.0) return std::nullopt;
  return cv::Point2d(sx / sw, sy / sw);
}

}  // namespace mpar::render::test
