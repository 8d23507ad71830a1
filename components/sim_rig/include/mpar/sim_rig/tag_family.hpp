// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

namespace mpar::sim_rig {

/// Families that can be printed: libapriltag's classic ones (white quiet zone, black border,
/// data bits inside), drawn from the family's `codes`, `bit_x`, `bit_y`.
const std::vector<std::string>& supported_tag_families();

struct TagFamilyInfo {
  int ncodes = 0;
  int width_at_border = 0;  ///< cells across the black border (apriltag's tag size)
  int total_width = 0;      ///< cells across including the white quiet zone
};

/// Throws std::invalid_argument for a family not in supported_tag_families().
TagFamilyInfo tag_family_info(const std::string& family);

/// Tag image, CV_8UC1, (total_width * px_per_cell)² pixels, row 0 at the tag's top, drawn as
/// apriltag lays tags out (bit i of the code, MSB first, is white when set, at cell
/// (bit_x[i], bit_y[i]) counted from the black border's top-left cell).
/// Throws std::invalid_argument for an unknown family, an id out of range or px_per_cell < 1.
cv::Mat draw_tag(const std::string& family, int id, int px_per_cell);

}  // namespace mpar::sim_rig
