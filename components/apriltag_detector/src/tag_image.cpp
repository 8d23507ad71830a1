// SPDX-License-Identifier: Apache-2.0
#include "mpar/apriltag_detector/tag_image.hpp"

#include <stdexcept>

#include "family.hpp"

namespace mpar::apriltag {
namespace {

detail::FamilyPtr family_or_throw(const std::string& family) {
  auto fam = detail::create_family(family);
  if (!fam) throw std::invalid_argument("unknown AprilTag family '" + family + "'");
  return fam;
}

}  // namespace

TagLayout tag_layout(const std::string& family) {
  auto fam = family_or_throw(family);
  TagLayout layout;
  layout.total_width_cells = fam->total_width;
  layout.width_at_border_cells = fam->width_at_border;
  layout.border_start_cells = (fam->total_width - fam->width_at_border) / 2;
  layout.code_count = static_cast<int>(fam->ncodes);
  return layout;
}

cv::Mat tag_cells(const std::string& family, int id) {
  auto fam = family_or_throw(family);
  if (id < 0 || id >= static_cast<int>(fam->ncodes)) {
    throw std::invalid_argument("tag id " + std::to_string(id) + " out of range for " + family + " (0.." +
                                std::to_string(fam->ncodes - 1) + ")");
  }
  const int total = fam->total_width;
  cv::Mat cells(total, total, CV_8UC1, cv::Scalar(0));
  // Normal families: white quiet ring at the outside, black border inside it. Reversed-border
  // families: the border itself is the white ring and data bits lie outside it too.
  const int ring_width = fam->width_at_border + (fam->reversed_border ? 0 : 2);
  const int ring_start = (total - ring_width) / 2;
  const int ring_end = ring_start + ring_width - 1;
  for (int i = ring_start; i <= ring_end; ++i) {
    cells.at<uint8_t>(ring_start, i) = 255;
    cells.at<uint8_t>(ring_end, i) = 255;
    cells.at<uint8_t>(i, ring_start) = 255;
    cells.at<uint8_t>(i, ring_end) = 255;
  }
  const uint32_t border_start = static_cast<uint32_t>((total - fam->width_at_border) / 2);
  const uint64_t code = fam->codes[id];
  for (uint32_t bit = 0; bit < fam->nbits; ++bit) {
    if ((code >> (fam->nbits - 1 - bit)) & 1u) {
      // bit_x/bit_y may be "negative" (outside the border) as wrapped unsigned values.
      const int x = static_cast<int>(fam->bit_x[bit] + border_start);
      const int y = static_cast<int>(fam->bit_y[bit] + border_start);
      cells.at<uint8_t>(y, x) = 255;
    }
  }
  return cells;
}

}  // namespace mpar::apriltag
