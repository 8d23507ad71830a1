// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace mpar::projection_planar {

/// One BIM item: an image pinned to four points of a plane of `world`.
struct ContentItem {
  std::string name;
  cv::Mat image_bgr;  ///< CV_8UC3
  /// World corners of the image's top-left, top-right, bottom-right, bottom-left (outer pixel edges).
  std::array<Eigen::Vector3d, 4> corners_world_m;
  /// Frame of the item's plane (plane = z = 0); identity for items in the world plane z = 0
  /// whose front faces +z.
  Eigen::Isometry3d T_world_plane = Eigen::Isometry3d::Identity();
  /// The paper's H_l^w: image pixels (OpenCV convention) to (x, y) on the item's plane.
  Eigen::Matrix3d H_plane_image = Eigen::Matrix3d::Identity();
};

struct Content {
  std::string frame_id = "world";
  std::vector<ContentItem> items;
};

/// Validates and completes an item: image non-empty (converted to BGR), corners finite, on one
/// plane (within `planarity_tolerance_m`), forming a convex, non-self-intersecting quad of
/// non-zero area. Throws std::invalid_argument naming `source` and the item.
ContentItem make_content_item(std::string name, const cv::Mat& image,
                              const std::array<Eigen::Vector3d, 4>& corners_world_m,
                              const std::string& source = "content", double planarity_tolerance_m = 5e-4);

/// Loads
///   content:
///     frame_id: world
///     planarity_tolerance_m: 0.0005          # optional
///     items:
///       - name: door
///         image: content/door_plan.png         # PNG/JPG, relative to this file's directory
///         corners_world_m: [[x,y,z], [x,y,z], [x,y,z], [x,y,z]]   # TL, TR, BR, BL of the image
///       - name: grid
///         pattern: {type: grid, width_px: 400, height_px: 200, cell_px: 50, line_px: 3,
///                   color_bgr: [0, 255, 0], background_bgr: [0, 0, 0]}
///         corners_world_m: [...]
/// Pattern types: checkerboard (cell_px), grid (cell_px, line_px), label (text, line_px border).
/// Every violation (unknown keys, missing files, bad corners, duplicate names) is reported.
Content load_content(const std::string& path);
Content parse_content(const std::string& yaml_text, const std::string& source, const std::string& base_dir);

/// Procedural item image (see load_content). Throws std::invalid_argument on bad parameters.
struct PatternSpec {
  std::string type = "checkerboard";  ///< checkerboard | grid | label
  int width_px = 400;
  int height_px = 300;
  int cell_px = 50;
  int line_px = 3;
  cv::Scalar color_bgr{255, 255, 255};
  cv::Scalar background_bgr{0, 0, 0};
  std::string text;

  void validate(const std::string& source = "pattern") const;
};
cv::Mat render_pattern(const PatternSpec& spec);

}  // namespace mpar::projection_planar
