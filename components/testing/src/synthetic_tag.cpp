// SPDX-License-Identifier: Apache-2.0
#include "mpar/testing/synthetic_tag.hpp"

#include <opencv2/imgproc.hpp>

#include <mpar/apriltag_detector/tag_image.hpp>

namespace mpar::apriltag::testing {
namespace {

std::array<cv::Point2d, 4> corner_cells(const std::string& family) {
  const TagLayout layout = tag_layout(family);
  const double lo = layout.border_start_cells;
  const double hi = lo + layout.width_at_border_cells;
  return {cv::Point2d(lo, hi), cv::Point2d(hi, hi), cv::Point2d(hi, lo), cv::Point2d(lo, lo)};
}

cv::Point2d apply(const cv::Matx33d& h, const cv::Point2d& p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

}  // namespace

cv::Mat render_tags(cv::Size size, const std::vector<SyntheticTag>& tags, int supersample) {
  const double ss = supersample;
  cv::Mat canvas(size.height * supersample, size.width * supersample, CV_8UC1, cv::Scalar(255));
  // Low-res pixel i spans [i-0.5, i+0.5]; its ss hi-res pixels have centres ss*i + (ss-1)/2 + k.
  const cv::Matx33d hi_from_px(ss, 0, (ss - 1) / 2, 0, ss, (ss - 1) / 2, 0, 0, 1);
  // Source pixel j of the cell image covers cells [j, j+1]: cell = src + 0.5.
  const cv::Matx33d cells_from_src(1, 0, 0.5, 0, 1, 0.5, 0, 0, 1);
  for (const auto& tag : tags) {
    const cv::Mat cells = tag_cells(tag.family, tag.id);
    const cv::Matx33d h = hi_from_px * tag.H_px_cells * cells_from_src;
    cv::warpPerspective(cells, canvas, cv::Mat(h), canvas.size(), cv::INTER_NEAREST, cv::BORDER_TRANSPARENT);
  }
  cv::Mat out;
  cv::resize(canvas, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

std::array<cv::Point2d, 4> expected_corners(const SyntheticTag& tag) {
  std::array<cv::Point2d, 4> out;
  const auto cells = corner_cells(tag.family);
  for (int k = 0; k < 4; ++k) out[k] = apply(tag.H_px_cells, cells[k]);
  return out;
}

cv::Matx33d homography_for_corners(const std::string& family, const std::array<cv::Point2d, 4>& corners_px) {
  const auto cells = corner_cells(family);
  std::vector<cv::Point2f> src, dst;
  for (int k = 0; k < 4; ++k) {
    src.emplace_back(static_cast<float>(cells[k].x), static_cast<float>(cells[k].y));
    dst.emplace_back(static_cast<float>(corners_px[k].x), static_cast<float>(corners_px[k].y));
  }
  return cv::Matx33d(cv::getPerspectiveTransform(src, dst));
}

}  // namespace mpar::apriltag::testing
