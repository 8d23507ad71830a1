// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace mpar::apriltag {

/// Layout of a family's printed tag in cells (one cell = one bit).
struct TagLayout {
  int total_width_cells = 0;
  /// The detected square (outer edge of the border) spans [border_start, border_start+width].
  int border_start_cells = 0;
  int width_at_border_cells = 0;
  int code_count = 0;
};

/// Throws std::invalid_argument for unknown families.
TagLayout tag_layout(const std::string& family);

/// The tag drawn from the family's codes: CV_8UC1, one pixel per cell, 0 black / 255 white.
/// Throws std::invalid_argument for unknown families or ids out of range.
cv::Mat tag_cells(const std::string& family, int id);

}  // namespace mpar::apriltag
