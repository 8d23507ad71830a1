// SPDX-License-Identifier: Apache-2.0
#pragma once

// Real photographs with reference corners (test/data/, see test/data/README.md) and the measures
// the tests and the sweep benchmark compute on them.

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "mpar/apriltag_detector/detector.hpp"

namespace mpar::apriltag::testing {

/// One reference tag: id and corners in OpenCV pixels, apriltag order.
struct ReferenceTag {
  int id = -1;
  std::array<cv::Point2d, 4> corners_px;
};

/// A photograph (grey) and its reference tags.
struct ReferencePhoto {
  std::string name;  ///< file stem
  cv::Mat grey;
  std::vector<ReferenceTag> tags;
};

/// The three tag36h11 photographs shipped in test/data/ (names in apriltag's repository).
std::vector<std::string> reference_photo_names();

/// Reads `<dir>/<name>.jpg` and `<dir>/<name>.txt`. The .txt holds one line per tag,
/// "id, (x y), (x y), (x y), (x y)", in libapriltag's pixel convention (+0.5 from OpenCV's);
/// the loader converts to OpenCV's. Throws std::runtime_error naming the file and line.
ReferencePhoto load_reference_photo(const std::string& dir, const std::string& name);

/// Independent reference: each edge of `approx` re-fitted as a line through the sub-pixel
/// maxima of the dark-to-bright gradient across it, corners = intersections of adjacent lines.
/// Keeps (and returns false for) the approximate corners when an edge has too few gradient
/// samples or a corner moves more than 3 px.
bool edge_fit_corners(const cv::Mat& grey, const std::array<cv::Point2d, 4>& approx,
                      std::array<cv::Point2d, 4>& fitted);

/// Shortest side of a quad, px.
double shortest_edge_px(const std::array<cv::Point2d, 4>& corners);

/// Detections matched to reference tags (same id, centre within half the reference's shortest
/// edge), with per-corner errors.
struct MatchResult {
  int reference_tags = 0;
  int matched = 0;
  int unmatched_detections = 0;       ///< detections no reference tag claims
  std::vector<double> corner_err_px;  ///< 4 per matched tag, same corner index
  std::vector<bool> reference_found;  ///< per reference tag
};

MatchResult match_to_reference(const std::vector<Detection>& detections, const std::vector<ReferenceTag>& reference);

}  // namespace mpar::apriltag::testing
