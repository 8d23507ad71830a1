// SPDX-License-Identifier: Apache-2.0
#pragma once
// The grey float image the dot and the projected-tag detectors both work on (private to the core).

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace mpar::projection_check::detail {

/// mono8 or bgr8 -> CV_32F grey (BGR weights of cv::COLOR_BGR2GRAY).
inline cv::Mat grey_float(const cv::Mat& image) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  return f;
}

}  // namespace mpar::projection_check::detail
