// SPDX-License-Identifier: Apache-2.0
#pragma once

// The rig calibration solver: camera intrinsics, projector intrinsics (the projector as an inverse
// camera) and T_camera_projector from views of a planar board whose points have camera pixels and
// projector pixels (the latter from projector_point_at). Initialised per device by
// cv::calibrateCamera, then refined jointly by a Levenberg-Marquardt bundle adjustment over both
// devices' intrinsics, every board pose and the rig transform. Middleware-free (Eigen + OpenCV).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::calibration {

/// One board point of one view. Pixels follow OpenCV's convention (integer = pixel centre).
struct BoardObservation {
  int id = 0;                                   ///< the board point's id (tag corner id, board corner index)
  Eigen::Vector3d board_m{0.0, 0.0, 0.0};       ///< position in the board frame, m; the board is planar, z = 0
  std::optional<Eigen::Vector2d> camera_px;     ///< where the camera saw it; empty when not seen or not detected
  std::optional<Eigen::Vector2d> projector_px;  ///< its projector pixel (local homography); empty when not decoded
};

/// The board at one rig pose.
struct CalibrationView {
  std::vector<BoardObservation> points;
};

/// Everything the solver needs.
struct RigSolverInput {
  std::vector<CalibrationView> views;
  int camera_width_px = 0;
  int camera_height_px = 0;
  int projector_width_px = 0;
  int projector_height_px = 0;
};

/// What is estimated and when the solve stops. Each comment says what the setting trades.
struct RigSolverSettings {
  /// Levenberg-Marquardt iterations of the joint refinement (and of each cv::calibrateCamera
  /// initialisation). Reaching it before convergence gives not_converged.
  int max_iterations = 100;
  /// The joint refinement has converged when an accepted step lowers the sum of squared residuals
  /// by less than this fraction. Smaller: more iterations for digits far below the noise.
  double convergence_tolerance = 1e-10;
  /// Distortion terms estimated (plumb_bob k1 k2 p1 p2 k3), for camera and projector alike; a term
  /// not estimated is held at 0. Fewer terms: a stiffer model, better conditioned with few views.
  bool estimate_k1_k2 = true;
  bool estimate_tangential = true;
  bool estimate_k3 = true;
  /// Views needed, each with at least min_points_per_view camera and as many projector points.
  /// Fewer: insufficient_data. Four is the least that leaves the 18 intrinsics and the rig
  /// transform over-determined with margin; more views of varied tilt constrain them better.
  int min_views = 4;
  /// Board points a view needs in the camera and in the projector to be used.
  int min_points_per_view = 10;
  /// Off: the result is the per-device cv::calibrateCamera intrinsics and the rig transform
  /// averaged over the views, without the joint refinement (for comparison; the refinement is what
  /// makes the projector and the rig transform consistent).
  bool joint_refinement = true;
  /// A focal length whose 1-sigma uncertainty exceeds this fraction of it means the views do not
  /// constrain the intrinsics (all fronto-parallel, all at one distance): degenerate.
  double max_relative_focal_sigma = 0.002;

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of RigSolverSettings: validate() and the README table come from it.
const params::Table<RigSolverSettings>& rig_solver_parameters();

/// Intrinsics of one device (camera, or projector as an inverse camera), plumb_bob as in ROS
/// camera_info: D = k1 k2 p1 p2 k3.
struct DeviceIntrinsics {
  int width_px = 0;
  int height_px = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::array<double, 5> D{0.0, 0.0, 0.0, 0.0, 0.0};
};

/// 1-sigma uncertainties of a device's intrinsics (0 for a term held fixed).
struct DeviceIntrinsicsSigma {
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  std::array<double, 5> D{0.0, 0.0, 0.0, 0.0, 0.0};
};

/// Per view: whether it was used and how well the model reproduces it.
struct ViewResult {
  bool used = false;  ///< false: fewer than min_points_per_view in camera or projector
  int camera_points = 0;
  int projector_points = 0;
  double camera_rms_px = 0.0;     ///< RMS reprojection error in the camera (0 when unused)
  double projector_rms_px = 0.0;  ///< RMS reprojection error in the projector (0 when unused)
  Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();  ///< the board pose, camera optical frame
};

/// The calibration and how good it is.
struct RigCalibration {
  /// invalid_input: image sizes not positive, a non-finite or non-planar board point;
  /// insufficient_data: fewer than min_views views with min_points_per_view points in both devices
  /// (the detail says how many there are and how many are needed); degenerate: the views do not
  /// constrain the intrinsics (rank-deficient normal matrix or a focal sigma above
  /// max_relative_focal_sigma); not_converged: max_iterations reached. The values are filled for
  /// degenerate and not_converged, but must not be written.
  Outcome outcome;
  DeviceIntrinsics camera;
  DeviceIntrinsics projector;
  /// Maps projector optical frame coordinates into the camera optical frame.
  Eigen::Isometry3d T_camera_projector = Eigen::Isometry3d::Identity();
  std::vector<ViewResult> views;  ///< one per input view, same order
  double camera_rms_px = 0.0;     ///< over every camera observation of the used views
  double projector_rms_px = 0.0;  ///< over every projector observation of the used views
  double rms_px = 0.0;            ///< over both
  /// 1-sigma uncertainties from the inverse normal matrix scaled by the residual variance.
  DeviceIntrinsicsSigma camera_sigma;
  DeviceIntrinsicsSigma projector_sigma;
  Eigen::Vector3d rotation_sigma_rad{0.0, 0.0, 0.0};   ///< of T_camera_projector's rotation vector
  Eigen::Vector3d translation_sigma_m{0.0, 0.0, 0.0};  ///< of T_camera_projector's translation
  int iterations = 0;                                  ///< of the joint refinement
  /// Smallest / largest eigenvalue of the Jacobi-scaled normal matrix (1 = perfectly conditioned).
  double normal_conditioning = 0.0;
};

/// Solves the rig calibration. Never throws on bad data (the outcome says what is wrong); throws
/// std::invalid_argument for invalid settings.
RigCalibration solve_rig_calibration(const RigSolverInput& input, const RigSolverSettings& settings);

}  // namespace mpar::calibration
