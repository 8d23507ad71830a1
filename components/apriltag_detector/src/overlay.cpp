// SPDX-License-Identifier: Apache-2.0
#include "mpar/apriltag_detector/overlay.hpp"

#include <opencv2/imgproc.hpp>

namespace mpar::apriltag {

void draw_detections(cv::Mat& bgr, const std::vector<Detection>& detections) {
  const cv::Scalar edge(0, 255, 0);
  const cv::Scalar first_corner(0, 0, 255);
  const cv::Scalar label(255, 64, 0);
  constexpr int kShift = 4;  // sub-pixel drawing
  constexpr double kScale = 1 << kShift;
  auto fixed = [&](const cv::Point2d& p) { return cv::Point(cvRound(p.x * kScale), cvRound(p.y * kScale)); };
  for (const auto& det : detections) {
    for (int k = 0; k < 4; ++k) {
      cv::line(bgr, fixed(det.corners_px[k]), fixed(det.corners_px[(k + 1) % 4]), edge, 2, cv::LINE_AA, kShift);
    }
    cv::circle(bgr, fixed(det.corners_px[0]), 5 << kShift, first_corner, 2, cv::LINE_AA, kShift);
    cv::putText(bgr, std::to_string(det.id), cv::Point(cvRound(det.centre_px.x) - 8, cvRound(det.centre_px.y) + 8),
                cv::FONT_HERSHEY_SIMPLEX, 0.8, label, 2, cv::LINE_AA);
  }
}

cv::Mat make_overlay(const cv::Mat& image, const std::string& encoding, const std::vector<Detection>& detections) {
  cv::Mat bgr;
  if (image.empty() || image.depth() != CV_8U) return bgr;
  if (encoding == "mono8" && image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else if (encoding == "bgr8" && image.channels() == 3) {
    bgr = image.clone();
  } else if (encoding == "rgb8" && image.channels() == 3) {
    cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  } else {
    return bgr;
  }
  draw_detections(bgr, detections);
  return bgr;
}

}  // namespace mpar::apriltag
