// SPDX-License-Identifier: Apache-2.0
#pragma once

// How far the current calibration files are off (mpar_calibrate --check): fresh views of the board
// are reprojected through the current camera and projector intrinsics and T_camera_projector, and
// the residuals say whether to recalibrate. Middleware-free (Eigen + OpenCV calib3d inside).

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/calibration/rig_solver.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::calibration {

/// When the check says recalibrate. Each comment says what the setting trades.
struct CheckSettings {
  /// Projector RMS (px) above which the rig must be recalibrated. A fresh calibration reproduces
  /// its views to ~0.3 px (decode noise, README); a rig bumped by 0.3 deg gives several px. Lower:
  /// catches smaller drifts, but noisy decodes trigger it.
  double recalibrate_projector_rms_px = 1.0;
  /// Camera RMS (px) above which the camera intrinsics must be recalibrated (focus, zoom, lens
  /// moved). A fresh calibration gives ~0.15 px.
  double recalibrate_camera_rms_px = 0.5;
  /// Views with enough points needed for a verdict; fewer: insufficient_data.
  int min_views = 1;
  /// Camera points a view needs for its board pose (solvePnP), and projector points for its
  /// projector RMS. Fewer: the view is flagged insufficient_data and left out.
  int min_points_per_view = 10;

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of CheckSettings: validate() and the README table come from it.
const params::Table<CheckSettings>& check_parameters();

/// One view through the current calibration.
struct ViewCheck {
  /// insufficient_data: fewer than min_points_per_view camera or projector points (the detail says
  /// which); invalid_input: a non-finite point; internal_error: solvePnP failed.
  /// Not ok: the view is not in the overall figures.
  Outcome outcome;
  int points = 0;                 ///< board points with camera_px
  int projector_points = 0;       ///< board points with projector_px
  double camera_rms_px = 0.0;     ///< reprojection RMS of the camera points at the solvePnP pose
  double projector_rms_px = 0.0;  ///< projector_px vs the board point predicted through the rig
  /// The board pose from the camera points alone (solvePnP, iterative, with the camera's K and D).
  Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
};

/// The verdict on the current calibration.
struct CalibrationCheck {
  /// invalid_input: intrinsics without positive size and focal lengths, a non-finite or non-rigid
  /// T_camera_projector; insufficient_data: fewer than min_views views ok (the detail gives the
  /// counts). ok otherwise, whether or not recalibrate.
  Outcome outcome;
  std::vector<ViewCheck> views;   ///< one per input view, same order
  double camera_rms_px = 0.0;     ///< over the camera points of the views that are ok
  double projector_rms_px = 0.0;  ///< over the projector points of the views that are ok
  int views_used = 0;
  /// A threshold is exceeded (only when outcome is ok).
  bool recalibrate = false;
  /// For people: which device is off, by how much against which limit, and what to do.
  std::string advice;
};

/// Checks the calibration (camera and projector intrinsics, T_camera_projector = projector optical
/// frame -> camera optical frame) against fresh views. Per view the board pose is solved from the
/// camera points with the camera's K and D; the board points are then mapped into the projector
/// frame through T_camera_projector and projected with the projector's K and D, and compared with
/// their decoded projector_px. Never throws on bad data; throws std::invalid_argument for invalid
/// settings.
CalibrationCheck check_calibration(const DeviceIntrinsics& camera, const DeviceIntrinsics& projector,
                                   const Eigen::Isometry3d& T_camera_projector,
                                   const std::vector<CalibrationView>& views, const CheckSettings& settings);

}  // namespace mpar::calibration
