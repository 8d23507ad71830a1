// SPDX-License-Identifier: Apache-2.0
#pragma once

// A planar scene rendered by OpenCV warps for the projection_check tests (not the simulator): the
// wall (z = 0 of the surface frame) with an optional poster, the projector light through the
// actual projector homography, the camera's optics blur, pixel integration (2x2 supersampling),
// gamma, noise and 8-bit quantisation. The rig is params/sim_rig.yaml's.

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/tag_map.hpp>

namespace mpar::projection_check::test {

struct Rig {
  planar_pose::CameraInfo camera;  ///< 1280x720, fx 605
  Eigen::Matrix3d K_projector;     ///< fx 1536, cy 880 (short throw)
  cv::Size projector_size{1920, 1080};
  Eigen::Isometry3d T_camera_surface;
  Eigen::Isometry3d T_camera_projector;

  Eigen::Matrix3d H_camera_surface() const;
  Eigen::Matrix3d H_projector_surface() const;
};

/// The camera `distance_m` in front of the surface point (0.3, 0.2), turned `yaw_deg` about its y axis.
Rig make_rig(double distance_m = 1.0, double yaw_deg = 20.0);

/// K [r1 r2 t] of a pose mapping surface coordinates into a pinhole's frame.
Eigen::Matrix3d plane_homography(const Eigen::Matrix3d& K, const Eigen::Isometry3d& T_device_surface);

struct FrameOptions {
  double blur_sigma_px = 0.0;  ///< optics, camera px (applied to linear light)
  double noise_sigma = 0.0;    ///< grey levels, after gamma
  double gamma = 1.0;          ///< the camera's encoding: v = 255 * x^(1/gamma)
  double ambient = 0.1;        ///< light on the wall besides the projector (projector white = 1)
  double exposure = 0.9;       ///< radiance scale before clipping
  bool poster = false;         ///< textured albedo (random blotches and blocks) instead of a uniform 0.7
  double content_level = 0.0;  ///< uniform projected content under the marks (0..1), also in the reference
  /// The projected content varies (random blotches, 0..2 x content_level, ~5 projector px) instead of uniform.
  bool textured_content = false;
  cv::Rect occluder;  ///< camera px hidden by a grey object in both frames (empty: none)
  /// Printed tags on the wall (drawn over the albedo from the family's codes, black 0.05, white 0.9).
  std::vector<planar_pose::TagMapEntry> tags;
  std::string tag_family = "tag36h11";
  unsigned seed = 1;
};

/// The frame showing the projector image `marks` (mono8; over the content) and the frame just before
/// without it, both mono8.
struct Frames {
  cv::Mat marks;
  cv::Mat reference;
};
Frames render_frames(const Rig& rig, const Eigen::Matrix3d& H_projector_surface_actual, const cv::Mat& marks,
                     const FrameOptions& options);

/// Where the actual projector puts a projector pixel, in camera px (the truth of a mark's centre).
Eigen::Vector2d truth_camera_px(const Rig& rig, const Eigen::Matrix3d& H_projector_surface_actual,
                                const Eigen::Vector2d& projector_px);

}  // namespace mpar::projection_check::test
