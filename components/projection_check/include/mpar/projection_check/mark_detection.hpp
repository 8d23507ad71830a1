// SPDX-License-Identifier: Apache-2.0
#pragma once

// Sub-pixel location of the projected dots in a camera frame (issue 14, "Measurement"). Each dot
// is searched in a window around its predicted camera pixel (from the tracked pose). With the frame
// just before (no marks) the difference image is used, so the poster or content under a dot does not
// bias it; without it, each window's background is its border's median (uniform backgrounds only).
// The centre is the background-subtracted intensity centroid in a circle re-centred until it stops
// moving. Middleware-free.

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::projection_check {

/// The search and the gates. Each comment says what the setting trades.
struct DetectionSettings {
  /// Half side of the square search window around the predicted pixel. Larger: tolerates a worse
  /// prediction, but must stay below half the dot spacing in the image or a neighbour is found.
  int search_radius_px = 15;
  /// Radius of the centroid circle. It must hold the whole blurred dot; larger adds noise.
  double centroid_radius_px = 8.0;
  /// Gaussian sigma of the smoothing used only to find the peak (not for the centroid).
  double peak_sigma_px = 1.5;
  /// Smallest peak of the (smoothed) difference, grey levels, for a dot to count as found.
  double min_contrast = 12.0;
  /// Smallest peak contrast in units of the window's noise (robust sigma of the difference).
  double min_contrast_to_noise = 6.0;
  /// Pixels counted in the centroid: above this share of the peak contrast. Higher: less noise in
  /// the tails, but more discretisation of the edge.
  double weight_threshold = 0.15;
  /// Share of the peak contrast above which a centroid weight no longer grows (1: plain weights).
  /// Below 1 the dot's inside weighs uniformly, so content or albedo varying under the dot moves
  /// the centroid less; only the edge pixels keep graded weights.
  /// 0.8 against 1 in the tests: textured content under the dots RMS 0.154 -> 0.122 px, the poster
  /// 0.055 -> 0.052 px, but a sharp clean frame 0.019 -> 0.035 px (fewer graded edge pixels).
  double weight_cap = 0.8;
  /// Grey level at or above which a camera pixel is clipped (washed out).
  double saturation_level = 250.0;
  /// Share of the dot's pixels (or of the window, when the dot vanished) that may be clipped.
  double max_saturated_fraction = 0.05;
  /// A found dot's integrated contrast below this share of the frame's median dot (needs 3 dots)
  /// is mostly hidden: refused as occluded. Perspective and distance spread the masses of whole
  /// dots (0.76..1.37 of the median in the tests' 20 deg view), so this gate is loose.
  double min_mass_ratio = 0.5;
  /// Smallest ratio of the minor to the major axis of the dot's second moments, absolute (a round
  /// dot ~1, a 60 deg view ~0.5, a half-hidden round dot ~0.55).
  double min_roundness = 0.3;
  /// Smallest roundness relative to the frame's median dot (needs 3 dots): the dots of one frame
  /// share the view, so a partly hidden one stands out (whole dots 0.94..1.06 in the tests, a
  /// half-hidden one 0.65). Its centroid would be pulled towards the visible part.
  double min_roundness_ratio = 0.8;
  /// Largest shift of the centroid between its last two iterations for it to count as converged.
  double converge_px = 0.005;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of DetectionSettings: validate() and the README table come from it.
const params::Table<DetectionSettings>& detection_parameters();

/// One mark in the camera frame.
struct DetectedMark {
  /// ok; insufficient_data: not found (no peak above min_contrast and min_contrast_to_noise, or the
  /// window is outside the frame); quality_gate: washed out (clipped pixels), occluded (too little
  /// integrated contrast or less round than the frame's others), or the centroid did not settle; invalid_input: the
  /// prediction is not finite.
  Outcome outcome;
  Eigen::Vector2d camera_px{0, 0};  ///< centroid, OpenCV convention; meaningful when usable()
  /// Peak contrast over the window's noise (robust sigma): the quality figure, higher is better.
  double contrast_to_noise = 0.0;
  double peak_contrast = 0.0;  ///< smoothed peak of the difference, grey levels
  double mass = 0.0;           ///< integrated background-subtracted contrast in the circle
  double roundness = 0.0;      ///< minor / major axis of the second moments
  double saturated_fraction = 0.0;
};

/// Locates each mark near its prediction. `frame` (mono8 or bgr8) shows the marks; `reference`
/// (same size and type, or empty) is the frame just before without them. Never throws on bad
/// frames: a wrong type or size gives every mark invalid_input. Throws std::invalid_argument for
/// settings that break a rule.
std::vector<DetectedMark> detect_marks(const cv::Mat& frame, const cv::Mat& reference,
                                       const std::vector<Eigen::Vector2d>& predicted_camera_px,
                                       const DetectionSettings& settings = DetectionSettings{});

}  // namespace mpar::projection_check
