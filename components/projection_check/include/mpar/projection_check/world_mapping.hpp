// SPDX-License-Identifier: Apache-2.0
#pragma once

// Camera pixels -> surface coordinates through the homography of the physical tags (the paper's
// H_w^c, issue 14 "Measurement", planar case), and the error of each mark: measured - planned, in
// the surface's x and y (mm). The surface frame is the tag map's board frame (z = 0 on the wall).
// Distortion is removed with the camera_info before any homography. Middleware-free.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/apriltag_detector/detector.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/tag_map.hpp>
#include <mpar/projection_check/mark_detection.hpp>
#include <mpar/projection_check/marks.hpp>

namespace mpar::projection_check {

/// The gates of H_w^c. Each comment says what the setting trades.
struct WorldMappingSettings {
  /// Fewest tag corners (of tags in the map) for the homography. 4 determine it exactly with no
  /// check; 8 (two tags) leave 8 residuals to judge it by.
  int min_corners = 8;
  /// Largest RMS of the corners' residual through the fitted homography (ideal camera px). A
  /// detector corner is ~0.1 px; a wrong map entry or a tag off the plane is several px.
  double max_corner_rms_px = 1.0;
  /// Smallest ratio of the smallest to the largest singular value of the corners' spread (centred,
  /// in px): corners on one line leave the homography undetermined across it.
  double min_spread_ratio = 0.02;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of WorldMappingSettings: validate() and the README table come from it.
const params::Table<WorldMappingSettings>& world_mapping_parameters();

/// The paper's H_w^c as an inverse: ideal (undistorted) camera px -> surface metres.
struct SurfaceHomography {
  /// ok; insufficient_data: fewer than min_corners corners of mapped tags; degenerate: the corners
  /// are (nearly) collinear or the DLT failed; quality_gate: the corner RMS is above the bound (the
  /// homography is still returned, to show it); invalid_input: a non-finite corner or camera_info.
  Outcome outcome;
  Eigen::Matrix3d H_surface_camera = Eigen::Matrix3d::Identity();
  int corners_used = 0;
  double corner_rms_px = 0.0;  ///< residual of the corners mapped surface -> camera, ideal px
};

/// Fits H from the detected corners of tags found in `tag_map` (others are ignored; duplicates of
/// an id use the first) to their board coordinates, by planar_pose's normalised DLT.
SurfaceHomography estimate_surface_homography(const std::vector<apriltag::Detection>& detections,
                                              const planar_pose::TagMap& tag_map, const planar_pose::CameraInfo& camera,
                                              const WorldMappingSettings& settings = WorldMappingSettings{});

/// One mark's measured position and its error.
struct MarkError {
  /// The detection's outcome if it was not usable (never a zero error), else that of the mapping:
  /// not_initialised if the homography is not usable, invalid_input if the point maps to infinity.
  Outcome outcome;
  int index = 0;
  Eigen::Vector2d planned_m{0, 0};
  Eigen::Vector2d measured_m{0, 0};  ///< meaningful when outcome.usable()
  double error_x_mm = 0.0;           ///< measured - planned; meaningful when outcome.usable()
  double error_y_mm = 0.0;
  double error_mm = 0.0;  ///< norm
};

/// Statistics over the usable marks only; missing marks are counted, not averaged as zero.
struct ErrorSummary {
  /// ok; insufficient_data when no mark is usable (the figures are then 0 and meaningless).
  Outcome outcome;
  int planned = 0;
  int usable = 0;
  double median_mm = 0.0;
  double rms_mm = 0.0;
  double max_mm = 0.0;
  double mean_x_mm = 0.0;  ///< the systematic part, in the surface's x and y
  double mean_y_mm = 0.0;
};

/// Surface metres of ideal camera px through H (nullopt-like: non-finite when at infinity).
Eigen::Vector2d camera_to_surface(const Eigen::Matrix3d& H_surface_camera, const Eigen::Vector2d& ideal_px);

/// Maps each detected mark (distorted camera px, as found in the frame) to the surface through
/// `homography` after undistorting with `camera`, and subtracts the planned position. `detected`
/// must be in layout order and of its size (else std::invalid_argument).
std::vector<MarkError> mark_errors(const MarkLayout& layout, const std::vector<DetectedMark>& detected,
                                   const SurfaceHomography& homography, const planar_pose::CameraInfo& camera);

/// Median, RMS, max and mean of the usable marks' errors.
ErrorSummary summarise(const std::vector<MarkError>& errors);

}  // namespace mpar::projection_check
