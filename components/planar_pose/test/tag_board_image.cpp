// SPDX-License-Identifier: Apache-2.0
#include "tag_board_image.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mpar/apriltag_detector/tag_image.hpp"

namespace mpar::planar_pose::testing {
namespace {

constexpr int kSupersample = 3;

}  // namespace

Eigen::Vector2d project_px(const CameraInfo& camera, const Eigen::Isometry3d& T_world_camera,
                           const Eigen::Vector3d& p_world) {
  return (camera.K * (T_world_camera.inverse() * p_world)).hnormalized();
}

cv::Mat draw_tag_board(const TagMap& map, const CameraInfo& camera, const Eigen::Isometry3d& T_world_camera,
                       double noise_grey, unsigned seed) {
  const int ss = kSupersample;
  const cv::Size hi_size(camera.width_px * ss, camera.height_px * ss);
  cv::Mat hi(hi_size, CV_8UC1, cv::Scalar(255));
  const apriltag::TagLayout layout = apriltag::tag_layout(map.family);
  // The detected square of a tag spans cells [lo, hi]; in apriltag corner order (bottom-left,
  // bottom-right, top-right, top-left, y up in the tag frame) with cell rows growing downwards.
  const double lo = layout.border_start_cells, up = lo + layout.width_at_border_cells;
  const std::vector<cv::Point2f> cell_corners = {
      {float(lo), float(up)}, {float(up), float(up)}, {float(up), float(lo)}, {float(lo), float(lo)}};
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  for (const auto& tag : map.tags) {
    std::vector<cv::Point2f> corners_hi;
    bool in_front = true;
    for (const auto& c : tag.corners_world_m) {
      in_front = in_front && (T_camera_world * c).z() > 0.05;
      const Eigen::Vector2d px = project_px(camera, T_world_camera, c);
      // Low-res pixel i spans [i - 0.5, i + 0.5]: its supersamples have centres ss i + (ss - 1) / 2 + k.
      corners_hi.emplace_back(static_cast<float>(ss * px.x() + (ss - 1) / 2.0),
                              static_cast<float>(ss * px.y() + (ss - 1) / 2.0));
    }
    if (!in_front) continue;
    const cv::Mat cells = apriltag::tag_cells(map.family, tag.id);
    // Source pixel j of the bitmap covers cells [j, j + 1]: cell coordinate = source + 0.5.
    const cv::Matx33d cells_from_source(1, 0, 0.5, 0, 1, 0.5, 0, 0, 1);
    const cv::Matx33d hi_from_cells(cv::getPerspectiveTransform(cell_corners, corners_hi));
    const cv::Matx33d hi_from_source = hi_from_cells * cells_from_source;
    // Warp only the tag's bounding box (the whole bitmap, white border included).
    std::vector<cv::Point2f> outline;
    for (const cv::Point2d s : {cv::Point2d(0, 0), cv::Point2d(cells.cols, 0), cv::Point2d(cells.cols, cells.rows),
                                cv::Point2d(0, cells.rows)}) {
      const cv::Vec3d q = hi_from_source * cv::Vec3d(s.x - 0.5, s.y - 0.5, 1.0);
      outline.emplace_back(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
    }
    const cv::Rect box = cv::boundingRect(outline) & cv::Rect(0, 0, hi.cols, hi.rows);
    if (box.empty()) continue;
    const cv::Matx33d shift(1, 0, -box.x, 0, 1, -box.y, 0, 0, 1);
    cv::Mat roi = hi(box);
    cv::warpPerspective(cells, roi, cv::Mat(shift * hi_from_source), box.size(), cv::INTER_NEAREST,
                        cv::BORDER_TRANSPARENT);
  }
  cv::Mat image;
  cv::resize(hi, image, cv::Size(camera.width_px, camera.height_px), 0, 0, cv::INTER_AREA);
  if (noise_grey > 0.0) {
    cv::Mat noise(image.size(), CV_32F);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_grey);
    cv::Mat f;
    image.convertTo(f, CV_32F);
    f += noise;
    f.convertTo(image, CV_8U);  // saturating
  }
  return image;
}

}  // namespace mpar::planar_pose::testing
