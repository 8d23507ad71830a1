// SPDX-License-Identifier: Apache-2.0
#pragma once

// A camera's view of projected patterns on a plane, rendered with OpenCV (not MPAR's simulator):
// projector gamma, the plane's homography into the camera, camera pixel integration, ambient light,
// non-uniform surface albedo, an occluder's shadow, lens blur and sensor noise.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "mpar/calibration/gray_code.hpp"

namespace mpar::calibration::testing {

struct SceneSettings {
  cv::Size camera_size{400, 300};
  /// Projector pixel coordinates -> camera pixel coordinates (OpenCV convention in both).
  cv::Matx33d projector_to_camera = cv::Matx33d::eye();
  double projector_gamma = 2.2;        ///< projector light = (grey / 255)^gamma
  double ambient_grey = 30.0;          ///< camera grey level of the ambient light on albedo 1
  double projector_gain_grey = 170.0;  ///< camera grey level of full projector white on albedo 1
  double albedo_left = 0.75;           ///< surface albedo at the left image edge, linear to ...
  double albedo_right = 1.0;           ///< ... the right edge
  cv::Rect shadow;                     ///< camera pixels an occluder keeps projector light from
  double blur_sigma_px = 0.8;          ///< camera lens blur (Gaussian), camera px
  double noise_sigma_grey = 2.0;       ///< sensor noise, grey levels
  int supersample = 4;                 ///< sub-samples per camera pixel side (pixel area integration)
  std::uint64_t seed = 13;
};

/// The camera frame of one projector image (mono8).
cv::Mat render_camera_frame(const SceneSettings& scene, const cv::Mat& projector_image, cv::RNG& rng);

/// The camera frames of a pattern sequence, one noise draw each from `scene.seed`.
std::vector<cv::Mat> render_sequence(const SceneSettings& scene, const std::vector<cv::Mat>& patterns);

/// The true projector coordinates of a camera point.
cv::Point2d camera_to_projector(const SceneSettings& scene, cv::Point2d camera_px);
cv::Point2d projector_to_camera(const SceneSettings& scene, cv::Point2d projector_px);

/// The scene the decoder and local-homography tests share: a 320x200 projector on a tilted plane
/// seen by a 400x300 camera, with a 50x50 px shadow; rendered once.
struct StandardScene {
  GrayCodeSettings gray;
  SceneSettings scene;
  std::vector<cv::Mat> frames;
  GrayCodeDecode decode;
};
const StandardScene& standard_scene();

/// The sim rig's sampling (params/sim_rig.yaml: ~2.5 projector px per camera px at every distance):
/// a 960x600 projector on a tilted plane filling most of a 400x300 camera, with a 40x40 px shadow,
/// lens blur `blur_sigma_px` (the sim rig's 0.5 by default) and noise 2 grey levels; decoded with
/// `skipped_low_bits` (rendered once per pair of values).
const StandardScene& coarse_scene(int skipped_low_bits, double blur_sigma_px = 0.5);

/// True when the camera pixel sees the projected area at least `margin_px` projector pixels inside
/// its edge and lies at least `shadow_margin_px` camera pixels outside the shadow.
bool fully_lit(const StandardScene& s, cv::Point2d camera_px, double margin_px, int shadow_margin_px);

}  // namespace mpar::calibration::testing
