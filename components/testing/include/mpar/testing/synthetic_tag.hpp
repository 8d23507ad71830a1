// SPDX-License-Identifier: Apache-2.0
#pragma once
// Synthetic AprilTag images with exactly known corners, for the detector's tests and the
// detection benchmarks. The namespace stays mpar::apriltag::testing: a namespace mpar::testing
// would hide gtest's ::testing from unqualified uses inside namespace mpar.

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mpar::apriltag::testing {

/// A tag placed in an image: `H_px_cells` maps tag cell coordinates (x right, y down, in cells of
/// the family's total width) to OpenCV pixel coordinates.
struct SyntheticTag {
  std::string family = "tag36h11";
  int id = 0;
  cv::Matx33d H_px_cells = cv::Matx33d::eye();
};

/// White mono8 image with the tags point-sampled at `supersample`x and box-filtered down, which
/// approximates exact area coverage (edge error <= 1/(2*supersample) px).
cv::Mat render_tags(cv::Size size, const std::vector<SyntheticTag>& tags, int supersample = 4);

/// True corners in OpenCV pixels, apriltag order (bottom-left, bottom-right, top-right, top-left).
std::array<cv::Point2d, 4> expected_corners(const SyntheticTag& tag);

/// Homography that maps the tag's detected square onto the given pixel quad (same corner order).
cv::Matx33d homography_for_corners(const std::string& family, const std::array<cv::Point2d, 4>& corners_px);

}  // namespace mpar::apriltag::testing
