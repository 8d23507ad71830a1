// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "mpar/apriltag_detector/detector.hpp"

namespace mpar::apriltag {

/// Draws quads, ids and corner 0 (bottom-left) of each detection onto a bgr8 image.
void draw_detections(cv::Mat& bgr, const std::vector<Detection>& detections);

/// A bgr8 copy of `image` (mono8/bgr8/rgb8) with the detections drawn; empty Mat on bad input.
cv::Mat make_overlay(const cv::Mat& image, const std::string& encoding, const std::vector<Detection>& detections);

}  // namespace mpar::apriltag
