// SPDX-License-Identifier: Apache-2.0
#pragma once

// The projected AprilTag, the paper's verification mark (section 4.3; issue 14 "Measurement"): an
// AprilTag planned at a place on the surface, drawn into the projector image as the exact
// perspective image of the planar tag, and its four corners found in the camera frame that shows
// it. In the difference image (frame - reference) projected light is light and the rest is black,
// so the tag needs a lit margin (quiet zone) for its black border to stand out; the detector then
// sees an ordinary dark-bordered tag. Middleware-free.
//
// libapriltag's corners are not sub-pixel here: a camera's response curve (gamma 2.2 in the tests)
// moves a blurred edge's crossing towards its dark side, and libapriltag's edges with it, so its
// corners sit 0.30..0.66 px RMS inside the tag (test_projected_tag, 0.9..1.4 m, 0..30 deg). The
// corners are therefore re-fitted from the quiet zone, whose two edges move by the same amount in
// opposite directions: 0.03..0.10 px RMS in the same views (0.08 px mean, 0.18 px worst over 96
// seeded poster views).

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/apriltag_detector/detector.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/projection_check/mark_detection.hpp>
#include <mpar/projection_check/world_mapping.hpp>

namespace mpar::projection_check {

/// The projected tag and the gates of its detection. Each comment says what it trades.
struct ProjectedTagSettings {
  /// Project and measure the tag at all (the dots do not depend on it).
  bool enabled = true;
  /// Family with a dark border (tag36h11, tag25h9, tag16h5): the lit quiet zone is its contrast.
  std::string family = "tag36h11";
  /// Not an id of the wall poster (0-13) nor of the corner scene (0), so the tag-map homography
  /// never takes the projected tag for a physical one.
  int id = 20;
  /// Centre of the tag in the surface frame (default: the middle of the wall's content area,
  /// |x| <= 0.45, 0.15 <= y <= 0.36).
  double centre_x_m = 0.0;
  double centre_y_m = 0.255;
  /// Edge of the black border square (the detected square). Larger: more pixels per cell (a
  /// steadier decode and edge fit at range and at steep angles), more content hidden.
  double edge_m = 0.08;
  /// Lit margin around the black border, in tag cells. The border is dark only against it, and the
  /// corner refinement uses both of its edges. Wider: harder for a dark patch of the wall to cut
  /// (1 cell needs the second, albedo-free search on some poster patches), more content hidden;
  /// corners measured equally well with 1, 2 and 3 (0.05..0.10 px RMS, test views).
  int quiet_zone_cells = 2;
  /// Grey level of the lit cells in the projector image (mono8).
  int intensity = 255;
  /// Largest distance of a detected corner from its prediction (camera px). Larger tolerates a
  /// worse tracked pose; a rotated or mirrored tag puts its corners about one edge away.
  double search_radius_px = 15.0;
  /// The difference's lit level (95th percentile in the tag's region, grey levels) below which no
  /// projected tag is taken to be there (not found, without running the detector).
  double min_contrast = 12.0;
  /// Grey level at or above which a camera pixel is clipped (washed out).
  double saturation_level = 250.0;
  /// Share of the frame's pixels over the lit square (tag + quiet zone) that may be clipped: a
  /// clipped edge moves the fitted corner towards the dark side.
  double max_saturated_fraction = 0.05;
  /// Re-fit the corners from the quiet zone's two edges (see ProjectedTagDetector::detect) instead
  /// of taking libapriltag's, which the camera's response curve pulls ~0.5 px into the tag.
  bool refine_corners = true;
  /// A refined corner farther than this from libapriltag's keeps libapriltag's and is degraded.
  double max_refine_shift_px = 2.5;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of ProjectedTagSettings: validate() and the README table come from it.
const params::Table<ProjectedTagSettings>& projected_tag_parameters();

/// The four corners of the black border square in the surface frame (x, y metres), in the order of
/// mpar::apriltag::Detection::corners_px and of the tag maps: bottom-left, bottom-right, top-right,
/// top-left, with the surface's y up. Throws std::invalid_argument for invalid settings.
std::array<Eigen::Vector2d, 4> planned_tag_corners(const ProjectedTagSettings& settings);

/// The drawn tag in the projector image.
struct ProjectedTagImage {
  /// ok; insufficient_data: the tag with its quiet zone is not wholly inside the projector image
  /// (unreachable; nothing drawn), or the tag is disabled (nothing drawn); invalid_input: the homography puts a corner
  /// of the lit square at infinity or behind the projector (nothing drawn).
  Outcome outcome;
  /// H * planned corner, same order as planned_tag_corners (OpenCV convention), also when not
  /// drawn; not finite when the homography puts a corner at infinity.
  std::array<Eigen::Vector2d, 4> projector_px;
};

/// Draws the tag with its lit quiet zone into `projector_mono8` (an existing CV_8UC1 image; other
/// marks may be in it) as the exact perspective image of the planar tag through
/// `H_projector_surface` (surface metres -> projector px): each pixel is the mean of 4x4 samples of
/// its footprint on the surface, and a pixel the lit square covers in part is blended with what was
/// there. Throws std::invalid_argument for invalid settings, an image that is not
/// a non-empty CV_8UC1, or a non-finite or singular homography.
ProjectedTagImage render_projected_tag(const ProjectedTagSettings& settings, const Eigen::Matrix3d& H_projector_surface,
                                       cv::Mat& projector_mono8);

/// The tag as found, beyond its four corners.
struct ProjectedTagDetection {
  /// One per planned corner, in planned_tag_corners' order; all four share the tag's outcome
  /// (degraded marks the corners that kept libapriltag's position). ok / degraded; insufficient_data:
  /// not found (no lit tag in the difference, the detector found no tag there, predictions outside
  /// the frame, tag disabled); quality_gate: wrong id, a corner farther than search_radius_px from
  /// its prediction (rotated, mirrored or mislocated), washed out; invalid_input: bad frame, reference
  /// or predictions. mass and roundness are 0 (they are the dots' figures); peak_contrast is the
  /// difference's lit level, contrast_to_noise that over the noise of the unlit surroundings.
  std::vector<DetectedMark> corners;
  int id = -1;                   ///< the id decoded nearest the prediction (-1: none)
  int hamming = 0;               ///< bits corrected in its decode
  double decision_margin = 0.0;  ///< libapriltag's decode margin
  /// RMS distance of the quiet zone's centre-line points from their fitted lines (camera px; 0
  /// without refinement).
  double edge_fit_rms_px = 0.0;
  /// Largest shift of a refined corner from libapriltag's (camera px; 0 without refinement).
  double refine_shift_px = 0.0;
  /// Mean shift of a single edge crossing towards the dark side (camera px; the camera's response
  /// curve and blur): what refining from the quiet zone's two edges cancels (0 without refinement).
  double edge_bias_px = 0.0;
};

/// Finds the projected tag near its predicted corners, reusing one libapriltag detector (building
/// one costs the family's decode table: keep this object between frames). Not thread-safe.
class ProjectedTagDetector {
 public:
  /// The detector runs with `detector_settings` except family (the tag's) and adaptive decimation
  /// (off: each call sees a crop of one tag, not a stream of frames). Throws std::invalid_argument for
  /// invalid settings of either kind.
  ProjectedTagDetector(const ProjectedTagSettings& settings, const apriltag::DetectorSettings& detector_settings);
  ~ProjectedTagDetector();
  ProjectedTagDetector(const ProjectedTagDetector&) = delete;
  ProjectedTagDetector& operator=(const ProjectedTagDetector&) = delete;

  /// `frame` (mono8 or bgr8) shows the tag; `reference` (same size and type, or empty: then the
  /// frame itself is searched, which only works on a uniform dark-ish background) is the frame just
  /// before without it. `predicted_corner_camera_px`: 4 camera px in planned order (from the tracked
  /// pose). The detector runs on the clipped difference in the predicted tag's region, contrast
  /// stretched (and, if that decodes no tag of the id, on the difference over the reference, which
  /// the wall's albedo does not scale); then the corners are re-fitted (see refine_corners). Never
  /// throws: bad input gives invalid_input, an OpenCV failure internal_error.
  ProjectedTagDetection detect(const cv::Mat& frame, const cv::Mat& reference,
                               const std::vector<Eigen::Vector2d>& predicted_corner_camera_px);

  const ProjectedTagSettings& settings() const { return settings_; }

 private:
  ProjectedTagDetection detect_checked(const cv::Mat& frame, const cv::Mat& reference,
                                       const std::vector<Eigen::Vector2d>& predicted);

  ProjectedTagSettings settings_;
  std::unique_ptr<apriltag::Detector> detector_;
};

/// ProjectedTagDetector::detect through a detector kept per thread and rebuilt only when `settings`
/// or `detector_settings` differ from the last call's (building one costs ~100 ms, detecting <1 ms).
/// Throws std::invalid_argument for invalid settings.
std::vector<DetectedMark> detect_projected_tag(const cv::Mat& frame, const cv::Mat& reference,
                                               const ProjectedTagSettings& settings,
                                               const std::vector<Eigen::Vector2d>& predicted_corner_camera_px,
                                               const apriltag::DetectorSettings& detector_settings);

/// The tag corners' errors as mark_errors gives the dots' (index = corner 0..3, planned from
/// planned_tag_corners): `detected` in planned order, of size 4 (else std::invalid_argument).
std::vector<MarkError> tag_corner_errors(const ProjectedTagSettings& settings,
                                         const std::vector<DetectedMark>& detected, const SurfaceHomography& homography,
                                         const planar_pose::CameraInfo& camera);

}  // namespace mpar::projection_check
