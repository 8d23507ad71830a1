// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/params/param_table.hpp>

#include "mpar/planar_pose/camera_info.hpp"
#include "mpar/projection_planar/content.hpp"

namespace mpar::projection_planar {

struct WarpSettings {
  /// Pre-distort the frame with the projector's lens model so that the lens undoes it.
  bool precompensate_distortion = false;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projection_planar warp settings") const;
};

/// The parameter table of WarpSettings (read at construction: the lens map is built once).
const params::Table<WarpSettings>& warp_parameters();

/// The paper's H_w^p = K_p [r1 r2 t] for a plane with frame T_projector_plane (plane z = 0).
Eigen::Matrix3d plane_to_projector_homography(const Eigen::Matrix3d& K_p, const Eigen::Isometry3d& T_projector_plane);

struct WarpStats {
  int items_drawn = 0;
  int items_outside = 0;     ///< entirely outside the projector frame
  int items_behind = 0;      ///< a corner at or behind the projector plane: not drawn
  double min_depth_m = 0.0;  ///< nearest item corner along the projector's z (0 if none)
  double max_depth_m = 0.0;
};

/// Renders planar content for a projector pose: each item through H_p^l = H_w^p H_l^w,
/// bilinear interpolation, composited in order over black, only within its bounding box.
/// Outside its image the item is transparent black and is sampled bilinearly like the inside, so
/// edges ramp over one source pixel with 50 % exactly on the image's outer pixel edge; overlapping
/// items are composited with that coverage as premultiplied alpha.
class PlanarWarper {
 public:
  /// Throws std::invalid_argument for an invalid projector model or empty content.
  PlanarWarper(Content content, planar_pose::CameraInfo projector, WarpSettings settings = {});

  /// H_p^l of item `index` (image pixels to ideal projector pixels).
  Eigen::Matrix3d item_homography(std::size_t index, const Eigen::Isometry3d& T_projector_world) const;

  /// Fills `frame` (reallocated to the projector size, CV_8UC3) with the content.
  WarpStats render(const Eigen::Isometry3d& T_world_projector, cv::Mat& frame);

  /// Depth range of all item corners in the projector frame (for plausibility checks).
  WarpStats depth_range(const Eigen::Isometry3d& T_world_projector) const;

  const Content& content() const { return content_; }
  const planar_pose::CameraInfo& projector() const { return projector_; }

 private:
  Content content_;
  planar_pose::CameraInfo projector_;
  WarpSettings settings_;
  std::vector<cv::Mat> coverage_;  // per item: 255 over the image (alpha source)
  cv::Mat colour_tmp_, alpha_tmp_;
  cv::Mat ideal_;        // undistorted frame when pre-compensating
  cv::Mat map1_, map2_;  // distorted projector pixel -> ideal pixel (fixed point)
};

}  // namespace mpar::projection_planar
