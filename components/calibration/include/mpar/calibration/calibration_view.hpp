// SPDX-License-Identifier: Apache-2.0
#pragma once

// One calibration view: the board points a camera frame shows, each with its projector pixel from
// the Gray code decode of the same rig pose (local homography), ready for solve_rig_calibration.
// Middleware-free.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <mpar/calibration/board.hpp>
#include <mpar/calibration/gray_code.hpp>
#include <mpar/calibration/local_homography.hpp>
#include <mpar/calibration/rig_solver.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>
#include <mpar/planar_pose/camera_info.hpp>

namespace mpar::calibration {

/// How a view is built and when it is refused. Each comment says what the setting trades.
struct ViewSettings {
  /// The local homography that gives each board point its projector pixel.
  LocalHomographySettings local_homography;
  /// Board points the camera must show, and of those points that must get a projector pixel, for
  /// the view to be ok. Matches RigSolverSettings::min_points_per_view by default: a view with fewer
  /// would not be used by the solver. Higher: refuses views of a board mostly out of view or unlit.
  int min_board_points = 10;

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of ViewSettings (the local homography's as local_homography.<name>):
/// validate() and the README table come from it.
const params::Table<ViewSettings>& view_parameters();

/// A board view with camera and projector pixels.
struct ViewCapture {
  /// invalid_input: the decode's images are not the detection's image size, or the detection is
  /// invalid_input itself; insufficient_data "board not in view ..." when the detection failed or
  /// has fewer than min_board_points points, "patterns not decodable at the board: N of M points
  /// decoded (projector off, occluded or over-exposed?)" when fewer than min_board_points got a
  /// projector pixel. The view is filled for insufficient_data (what was found), empty for
  /// invalid_input.
  Outcome outcome;
  /// Every detected board point with camera_px; projector_px where projector_point_at was ok.
  CalibrationView view;
  int board_points = 0;      ///< detected board points (= view.points.size())
  int projector_points = 0;  ///< of those, with a projector pixel
  /// Per detected board point (same order as view.points): projector_point_at's outcome.
  std::vector<Outcome> point_outcomes;
};

/// Builds the view of one rig pose from the board detection in the camera frame and the Gray code
/// decode of the same pose. Never throws on bad data; throws std::invalid_argument for invalid
/// settings. Board point ids the board does not know are invalid_input (a detection of another board).
ViewCapture make_calibration_view(const BoardModel& board, const BoardDetection& detection,
                                  const GrayCodeDecode& decode, const ViewSettings& settings);

/// The patterns must be made for the projector that shows them: a decode of patterns of another
/// size gives projector pixels of a different projector, and nothing in the frames shows it (codes
/// beyond the pattern size are rejected, smaller ones look fine). This compares the Gray code
/// settings (the pattern size) with the projector's camera_info: invalid_input naming both sizes
/// when they differ or either is not positive, ok otherwise. Call it once before showing patterns.
Outcome check_projector_size(const GrayCodeSettings& gray, const planar_pose::CameraInfo& projector);

}  // namespace mpar::calibration
