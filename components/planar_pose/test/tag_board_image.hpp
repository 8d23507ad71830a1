// SPDX-License-Identifier: Apache-2.0
#pragma once
// Camera images of a tag map drawn with OpenCV: each tag's bitmap (libapriltag's tag36h11 codes,
// through the detector core's tag_cells) warped by the homography its four world corners make
// under a known pinhole pose, 3x supersampled and area-averaged, on a white wall, with fixed-seed
// sensor noise. Independent of MPAR's OSMesa renderer and simulator.

#include <opencv2/core.hpp>

#include <Eigen/Geometry>

#include "mpar/planar_pose/camera_info.hpp"
#include "mpar/planar_pose/tag_map.hpp"

namespace mpar::planar_pose::testing {

/// Mono8 image of `map` seen from T_world_camera by the pinhole `camera` (no distortion).
cv::Mat draw_tag_board(const TagMap& map, const CameraInfo& camera, const Eigen::Isometry3d& T_world_camera,
                       double noise_grey, unsigned seed);

/// Ideal pixels of a world point (OpenCV convention: integer = pixel centre).
Eigen::Vector2d project_px(const CameraInfo& camera, const Eigen::Isometry3d& T_world_camera,
                           const Eigen::Vector3d& p_world);

}  // namespace mpar::planar_pose::testing
