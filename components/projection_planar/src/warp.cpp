// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_planar/warp.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace mpar::projection_planar {
namespace {

cv::Matx33d to_cv(const Eigen::Matrix3d& m) {
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  return out;
}

// Premultiplied "over": dst = colour + dst * (1 - alpha).
void composite_over(const cv::Mat& colour, const cv::Mat& alpha, cv::Mat& dst) {
  for (int y = 0; y < dst.rows; ++y) {
    const auto* c = colour.ptr<cv::Vec3b>(y);
    const auto* a = alpha.ptr<uint8_t>(y);
    auto* d = dst.ptr<cv::Vec3b>(y);
    for (int x = 0; x < dst.cols; ++x) {
      const int keep = 255 - a[x];
      for (int k = 0; k < 3; ++k) {
        d[x][k] = cv::saturate_cast<uint8_t>(c[x][k] + (d[x][k] * keep + 127) / 255);
      }
    }
  }
}

}  // namespace

Eigen::Matrix3d plane_to_projector_homography(const Eigen::Matrix3d& K_p, const Eigen::Isometry3d& T_projector_plane) {
  Eigen::Matrix3d rt;
  rt.col(0) = T_projector_plane.linear().col(0);
  rt.col(1) = T_projector_plane.linear().col(1);
  rt.col(2) = T_projector_plane.translation();
  return K_p * rt;
}

const params::Table<WarpSettings>& warp_parameters() {
  using S = WarpSettings;
  static const params::Table<S> table = {
      params::field(
          "precompensate_distortion", &S::precompensate_distortion, "",
          "pre-distort frames with the projector's lens model so that the lens undoes it (a full-frame remap)"),
  };
  return table;
}

void WarpSettings::validate(const std::string& source) const {
  params::throw_if_any(source, params::violations(warp_parameters(), *this));
}

PlanarWarper::PlanarWarper(Content content, planar_pose::CameraInfo projector, WarpSettings settings)
    : content_(std::move(content)), projector_(std::move(projector)), settings_(settings) {
  projector_.validate("projector camera_info");
  if (content_.items.empty()) throw std::invalid_argument("content: no items");
  for (const auto& item : content_.items) coverage_.emplace_back(item.image_bgr.size(), CV_8UC1, cv::Scalar(255));
  if (settings_.precompensate_distortion && projector_.has_distortion()) {
    // For each physical projector pixel, the ideal pixel whose ray it emits.
    std::vector<Eigen::Vector2d> pixels;
    pixels.reserve(static_cast<std::size_t>(projector_.width_px) * static_cast<std::size_t>(projector_.height_px));
    for (int y = 0; y < projector_.height_px; ++y)
      for (int x = 0; x < projector_.width_px; ++x) pixels.emplace_back(x, y);
    const auto ideal = planar_pose::undistort_pixels(projector_, pixels);
    cv::Mat map(projector_.height_px, projector_.width_px, CV_32FC2);
    for (int y = 0; y < projector_.height_px; ++y) {
      auto* row = map.ptr<cv::Vec2f>(y);
      for (int x = 0; x < projector_.width_px; ++x) {
        const auto& p = ideal[static_cast<std::size_t>(y) * static_cast<std::size_t>(projector_.width_px) +
                              static_cast<std::size_t>(x)];
        row[x] = cv::Vec2f(static_cast<float>(p.x()), static_cast<float>(p.y()));
      }
    }
    cv::convertMaps(map, cv::noArray(), map1_, map2_, CV_16SC2);
  }
}

Eigen::Matrix3d PlanarWarper::item_homography(std::size_t index, const Eigen::Isometry3d& T_projector_world) const {
  const ContentItem& item = content_.items.at(index);
  return plane_to_projector_homography(projector_.K, T_projector_world * item.T_world_plane) * item.H_plane_image;
}

WarpStats PlanarWarper::depth_range(const Eigen::Isometry3d& T_world_projector) const {
  WarpStats stats;
  const Eigen::Isometry3d T_projector_world = T_world_projector.inverse();
  bool first = true;
  for (const auto& item : content_.items) {
    for (const auto& c : item.corners_world_m) {
      const double z = (T_projector_world * c).z();
      stats.min_depth_m = first ? z : std::min(stats.min_depth_m, z);
      stats.max_depth_m = first ? z : std::max(stats.max_depth_m, z);
      first = false;
    }
  }
  return stats;
}

WarpStats PlanarWarper::render(const Eigen::Isometry3d& T_world_projector, cv::Mat& frame) {
  const bool distort = !map1_.empty();
  cv::Mat& target = distort ? ideal_ : frame;
  target.create(projector_.height_px, projector_.width_px, CV_8UC3);
  target.setTo(cv::Scalar::all(0));
  WarpStats stats = depth_range(T_world_projector);
  const Eigen::Isometry3d T_projector_world = T_world_projector.inverse();
  const cv::Rect frame_rect(0, 0, projector_.width_px, projector_.height_px);
  std::vector<cv::Rect> drawn;
  for (std::size_t i = 0; i < content_.items.size(); ++i) {
    const ContentItem& item = content_.items[i];
    bool behind = false;
    for (const auto& c : item.corners_world_m) behind = behind || !((T_projector_world * c).z() > 1e-6);
    const Eigen::Matrix3d h_item = item_homography(i, T_projector_world);
    // The bilinear edge ramp reaches half a source pixel beyond the image: bound that.
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    const double w = item.image_bgr.cols, hgt = item.image_bgr.rows;
    for (const Eigen::Vector2d& p :
         {Eigen::Vector2d(-1, -1), Eigen::Vector2d(w, -1), Eigen::Vector2d(w, hgt), Eigen::Vector2d(-1, hgt)}) {
      const Eigen::Vector3d q = h_item * p.homogeneous();
      if (!(q.z() > 0.0)) {
        behind = true;
        break;
      }
      x0 = std::min(x0, q.x() / q.z());
      x1 = std::max(x1, q.x() / q.z());
      y0 = std::min(y0, q.y() / q.z());
      y1 = std::max(y1, q.y() / q.z());
    }
    if (behind) {
      ++stats.items_behind;
      continue;
    }
    // Pixel centres within [x0, x1] are the only ones the item can cover.
    const cv::Rect box(
        cv::Point(static_cast<int>(std::floor(std::max(x0, -1.0))), static_cast<int>(std::floor(std::max(y0, -1.0)))),
        cv::Point(static_cast<int>(std::ceil(std::min(x1, 1e5))) + 1,
                  static_cast<int>(std::ceil(std::min(y1, 1e5))) + 1));
    const cv::Rect roi = box & frame_rect;
    if (roi.empty()) {
      ++stats.items_outside;
      continue;
    }
    Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
    shift(0, 2) = -roi.x;
    shift(1, 2) = -roi.y;
    const Eigen::Matrix3d h = shift * h_item;
    const cv::Mat hc(to_cv(h));
    cv::Mat dst = target(roi);
    bool overlaps = false;
    for (const cv::Rect& r : drawn) overlaps = overlaps || (r & roi).area() > 0;
    if (!overlaps) {
      // Nothing below but black: the warp with a black border is already the composite.
      cv::warpPerspective(item.image_bgr, dst, hc, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                          cv::Scalar::all(0));
    } else {
      cv::warpPerspective(item.image_bgr, colour_tmp_, hc, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                          cv::Scalar::all(0));
      cv::warpPerspective(coverage_[i], alpha_tmp_, hc, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                          cv::Scalar(0));
      composite_over(colour_tmp_, alpha_tmp_, dst);
    }
    drawn.push_back(roi);
    ++stats.items_drawn;
  }
  if (distort) {
    cv::remap(ideal_, frame, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  }
  return stats;
}

}  // namespace mpar::projection_planar
