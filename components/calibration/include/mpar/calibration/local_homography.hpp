// SPDX-License-Identifier: Apache-2.0
#pragma once

// Sub-pixel projector coordinates of a camera point by a local homography (Moreno & Taubin 2012,
// "Simple, accurate, and robust projector-camera calibration"): the decoded camera pixels in a
// window around the point are fitted by one homography camera -> projector, which then maps the
// point itself. Averaging a few hundred integer-valued decodes gives a fraction of a projector
// pixel, and the fit stays local, so lens distortion does not bias it. Middleware-free.

#include <string>

#include <opencv2/core.hpp>

#include <mpar/calibration/gray_code.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::calibration {

/// The window and the robust fit. Each comment says what the setting trades.
struct LocalHomographySettings {
  /// Side of the square window of camera pixels centred on the point (odd, >= 5). Larger: more
  /// decodes averaged (less quantisation noise), but more lens distortion and surface curvature
  /// inside the window and more points lost near borders and shadows.
  int window_px = 31;
  /// Share of the window's pixels that must have decoded (0..1]. Higher: points near the edge of
  /// the projected area or a shadow are refused instead of fitted from one side.
  double min_valid_fraction = 0.6;
  /// Residual (projector px) above which a decoded pixel is dropped after the least-squares fit,
  /// before the refit. Decodes are integers, so a correct one is within ~0.5 px; a one-off decode
  /// at a stripe edge is ~1 px away, a wrong bit far more.
  double outlier_threshold_px = 1.0;
  /// Conditioning below which the result is refused as degenerate: the ratio of the second-smallest
  /// to the largest singular value of the normalised least-squares system (camera points on a line)
  /// and of the smallest to the largest of the normalised homography (the window sees one projector
  /// row, column or pixel). A well-lit window measures ~0.37 and ~0.96; degenerate ones ~0.
  double min_singular_ratio = 0.01;

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of LocalHomographySettings: validate() and the README table come from it.
const params::Table<LocalHomographySettings>& local_homography_parameters();

/// The projector coordinates of one camera point.
struct ProjectorPoint {
  /// invalid_input: non-finite point or a decode without matching CV_32F/CV_8U images;
  /// insufficient_data: fewer than min_valid_fraction of the window decoded, or fewer survived the
  /// outlier rejection; degenerate: the window's decodes do not determine a homography. ok otherwise.
  Outcome outcome;
  cv::Point2d projector_px{0.0, 0.0};  ///< OpenCV convention (integer = projector pixel centre)
  double rms_px = 0.0;                 ///< RMS residual of the final fit over its inliers, projector px
  int window_pixels = 0;               ///< pixels in the window (inside the camera image or not)
  int valid_pixels = 0;                ///< of those, decoded
  int inliers = 0;                     ///< of those, kept by the final fit
};

/// Fits the local homography around `camera_px` (OpenCV convention) and maps the point. Never
/// throws on bad data (the outcome says what is wrong); throws std::invalid_argument for invalid
/// settings.
ProjectorPoint projector_point_at(const GrayCodeDecode& decode, cv::Point2d camera_px,
                                  const LocalHomographySettings& settings);

}  // namespace mpar::calibration
