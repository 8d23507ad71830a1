// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/tag_family.hpp>

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>

#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>

namespace mpar::sim_rig {
namespace {

using FamilyPtr = std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)>;

FamilyPtr create_family(const std::string& family) {
  if (family == "tag36h11") return FamilyPtr(tag36h11_create(), tag36h11_destroy);
  if (family == "tag25h9") return FamilyPtr(tag25h9_create(), tag25h9_destroy);
  if (family == "tag16h5") return FamilyPtr(tag16h5_create(), tag16h5_destroy);
  std::string known;
  for (const auto& f : supported_tag_families()) known += " " + f;
  throw std::invalid_argument("unknown tag family '" + family + "' (supported:" + known + ")");
}

}  // namespace

const std::vector<std::string>& supported_tag_families() {
  static const std::vector<std::string> families = {"tag36h11", "tag25h9", "tag16h5"};
  return families;
}

TagFamilyInfo tag_family_info(const std::string& family) {
  const FamilyPtr f = create_family(family);
  return TagFamilyInfo{static_cast<int>(f->ncodes), f->width_at_border, f->total_width};
}

cv::Mat draw_tag(const std::string& family, int id, int px_per_cell) {
  const FamilyPtr f = create_family(family);
  if (id < 0 || id >= static_cast<int>(f->ncodes)) {
    throw std::invalid_argument("tag id " + std::to_string(id) + " out of range for " + family + " (0.." +
                                std::to_string(f->ncodes - 1) + ")");
  }
  if (px_per_cell < 1) throw std::invalid_argument("px_per_cell must be >= 1");
  const int cells = f->total_width;
  const int border_start = (f->total_width - f->width_at_border) / 2;
  cv::Mat grid(cells, cells, CV_8UC1, cv::Scalar(255));
  grid(cv::Rect(border_start, border_start, f->width_at_border, f->width_at_border)).setTo(0);
  const std::uint64_t code = f->codes[id];
  for (std::uint32_t i = 0; i < f->nbits; ++i) {
    if ((code >> (f->nbits - 1 - i)) & 1U) {
      grid.at<uchar>(static_cast<int>(f->bit_y[i]) + border_start, static_cast<int>(f->bit_x[i]) + border_start) = 255;
    }
  }
  cv::Mat image;
  image.create(cells * px_per_cell, cells * px_per_cell, CV_8UC1);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) image.at<uchar>(r, c) = grid.at<uchar>(r / px_per_cell, c / px_per_cell);
  }
  return image;
}

}  // namespace mpar::sim_rig
