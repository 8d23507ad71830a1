// SPDX-License-Identifier: Apache-2.0
#pragma once

// Closed-loop correction of the projector calibration (issue 14, section 3), the estimator: from
// marks projected at planned world points and measured by the camera where they landed on the
// surface, over recent frames, a small correction of T_camera_projector and of the projector
// intrinsics (fx, fy, cx, cy) by a robust Levenberg-Marquardt. And the Corrector that keeps the
// window of observations, applies a correction only when it lowers the residual and rolls it back
// when later marks are explained worse by it than by the calibration it replaced. Middleware-free
// (Eigen); the node side (topics, applying it to the projection nodes) is the integrator's.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::projection_correction {

/// The part of the rig calibration the correction moves: the projector's pinhole intrinsics
/// (OpenCV pixel convention, integer = pixel centre; no distortion) and T_camera_projector (maps
/// projector optical frame coordinates into the camera optical frame).
struct ProjectorCalibration {
  double fx_px = 1536.0;
  double fy_px = 1536.0;
  double cx_px = 960.0;
  double cy_px = 880.0;
  Eigen::Isometry3d T_camera_projector = Eigen::Isometry3d::Identity();
};

/// A plane in world coordinates: the points X with normal . X + d_m = 0 (normal of unit length).
struct Plane {
  Eigen::Vector3d normal{0.0, 0.0, 1.0};
  double d_m = 0.0;
};

/// One verification mark of one frame.
struct Mark {
  Eigen::Vector3d planned_world_m{0.0, 0.0, 0.0};  ///< where the content put it (on the surface)
  Eigen::Vector3d landed_world_m{0.0, 0.0, 0.0};   ///< where the camera measured it landed (on the surface)
  /// Non-planar surfaces: the surface normal at the landed point (world); the mark's surface is then
  /// the plane through landed_world_m with this normal. Empty: the observation's surface plane.
  std::optional<Eigen::Vector3d> surface_normal_world;
};

/// The marks of one camera frame and what they were drawn with.
struct Observation {
  double stamp_s = 0.0;                                              ///< camera stamp (window age)
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  ///< from the tag tracking
  ProjectorCalibration calibration;                                  ///< the calibration the marks were drawn with
  Plane surface_world;  ///< the surface the marks lie on (unless a mark gives its normal)
  std::vector<Mark> marks;
};

/// Which focal lengths the correction moves.
enum class FocalMode : std::uint8_t {
  fixed,     ///< fx, fy held
  common,    ///< one scale for fx and fy (keeps the aspect ratio)
  separate,  ///< a scale each
};

/// The robust loss of the fit (per mark, on the in-plane distance).
enum class Loss : std::uint8_t {
  huber,   ///< quadratic below loss_scale_mm, linear above: outliers weigh less
  cauchy,  ///< log(1 + (e / scale)^2): far outliers weigh almost nothing
};

/// What the estimator fits and what it refuses. Each comment says what the setting trades.
struct CorrectionSettings {
  /// Parameters estimated; the others are held at the reference calibration.
  bool estimate_rotation = true;
  bool estimate_translation = true;
  FocalMode focal = FocalMode::common;
  bool estimate_principal_point = true;
  Loss loss = Loss::huber;
  /// In-plane distance where the loss stops being quadratic: about 3x the marks' measurement noise.
  double loss_scale_mm = 1.0;
  /// Marks whose residual after the fit exceeds this are outliers: not in the RMS, sigma or gate.
  double outlier_threshold_mm = 5.0;
  int max_iterations = 50;
  /// Relative drop of the robust cost below which an accepted step ends the fit (1e-7 of a cost
  /// made of 0.2 mm residuals moves the estimate far below its sigma).
  double convergence_tolerance = 1e-7;
  /// Bounds on how far a correction may move the calibration; beyond: quality_gate.
  double max_translation_mm = 10.0;
  double max_rotation_deg = 1.0;
  double max_focal_percent = 3.0;
  double max_principal_point_px = 30.0;
  /// Usable marks (in front of the projector, hitting the surface) needed; fewer: insufficient_data.
  int min_marks = 20;
  /// Distinct camera poses needed (see min_pose_separation_*); fewer: insufficient_data.
  int min_poses = 3;
  /// Two camera poses are distinct when they differ by this much in position or in orientation.
  double min_pose_separation_m = 0.05;
  double min_pose_separation_deg = 5.0;
  /// Smallest / largest eigenvalue of the Jacobi-scaled normal matrix below which the layout leaves
  /// a direction unconstrained: degenerate.
  double min_conditioning = 1e-5;
  /// A parameter whose 1-sigma exceeds this fraction of its bound is not constrained: degenerate.
  double max_sigma_fraction = 0.2;
  /// The RMS after must be below (1 - this) x the RMS before, else quality_gate: a correction within
  /// the noise is not worth applying.
  double min_improvement_fraction = 0.1;

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of CorrectionSettings: validate() and the README table come from it.
const params::Table<CorrectionSettings>& correction_parameters();

/// A correction relative to a reference calibration: T_camera_projector' has rotation
/// exp(rotation_rad) * R and translation t + translation_m (camera frame: the projector turns
/// about its own centre), fx' = fx (1 + focal_x_scale), fy' = fy (1 + focal_y_scale), cx' = cx + cx_px, cy' = cy +
/// cy_px.
struct Correction {
  Eigen::Vector3d rotation_rad{0.0, 0.0, 0.0};  ///< rotation vector, camera frame
  Eigen::Vector3d translation_m{0.0, 0.0, 0.0};
  double focal_x_scale = 0.0;
  double focal_y_scale = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
};

/// `reference` moved by `correction`.
ProjectorCalibration apply_correction(const ProjectorCalibration& reference, const Correction& correction);

/// One mark's residuals (in the surface plane) with the reference and with the corrected calibration.
struct MarkResidual {
  int observation = 0;  ///< index into the input's observations
  int mark = 0;         ///< index into that observation's marks
  double before_mm = 0.0;
  double after_mm = 0.0;
  bool inlier = false;
};

/// The estimate and how good it is.
struct CorrectionResult {
  /// invalid_input: a non-finite value, a zero normal or non-positive focal length; insufficient_data:
  /// fewer than min_marks usable marks or min_poses distinct poses (the detail says how many);
  /// degenerate: the layout does not constrain the selected parameters (conditioning or sigma, the
  /// detail names the parameter); not_converged: max_iterations reached; quality_gate: the correction
  /// exceeds a bound or the RMS after is not lower enough than before (never make things worse).
  /// The values are filled for not_converged, quality_gate and a degenerate found at the solution (one
  /// found before the fit, by the conditioning at the reference, fills only rms_before_mm, marks,
  /// poses and normal_conditioning); they must not be applied.
  Outcome outcome;
  ProjectorCalibration corrected;
  Correction correction;
  /// 1-sigma uncertainties (inverse normal matrix over the inliers scaled by their residual
  /// variance); 0 for a parameter held.
  Correction sigma;
  double rms_before_mm = 0.0;  ///< over the inliers, with the reference calibration
  double rms_after_mm = 0.0;   ///< over the inliers, with the corrected calibration
  double median_before_mm = 0.0;
  double median_after_mm = 0.0;
  int marks = 0;    ///< usable marks
  int inliers = 0;  ///< of the usable marks
  int poses = 0;    ///< distinct camera poses
  int iterations = 0;
  double normal_conditioning = 0.0;  ///< smallest / largest eigenvalue, Jacobi-scaled, inliers
  std::vector<MarkResidual> residuals;
};

/// Estimates the correction of `reference` that best explains where the marks of `observations`
/// landed: a mark drawn at projector pixel u = project(calibration of its observation, planned
/// point) landed where the ray of the true projector through u meets the surface, and the true
/// projector is reference moved by the correction. Never throws on bad data; throws
/// std::invalid_argument for invalid settings.
CorrectionResult estimate_correction(const std::vector<Observation>& observations,
                                     const ProjectorCalibration& reference, const CorrectionSettings& settings);

/// The in-plane distance (mm) of each usable mark between where it landed and where `truth` would
/// have put it (the residual of the hypothesis "truth is the projector"); the marks behind the
/// projector or missing the surface are left out.
std::vector<double> mark_residuals_mm(const std::vector<Observation>& observations, const ProjectorCalibration& truth);

/// The Corrector's window and when it judges a correction.
struct CorrectorSettings {
  CorrectionSettings estimator;
  /// Newest observations kept; older ones are dropped.
  int max_observations = 60;
  /// Observations older than this (camera stamps, to the newest) are dropped.
  double max_age_s = 10.0;
  /// Marks drawn with an applied correction needed before it is judged (kept or rolled back).
  int verify_min_marks = 20;
  /// Rolled back when the corrected calibration's RMS on the later marks exceeds (1 + this) x the
  /// RMS of the calibration it replaced on the same marks (0: any worsening rolls back).
  double rollback_margin = 0.0;

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of CorrectorSettings (the estimator's rows under "estimator.").
const params::Table<CorrectorSettings>& corrector_parameters();

/// Where the Corrector is.
enum class CorrectorState : std::uint8_t {
  collecting,   ///< no correction pending: estimating from the window
  verifying,    ///< a correction is applied and marks drawn with it are being collected
  accepted,     ///< the last correction explained the later marks better: kept; estimating again
  rolled_back,  ///< the last correction explained the later marks worse: the one before is back
};

/// "collecting", "verifying", "accepted", "rolled_back".
const char* state_name(CorrectorState state);

/// Keeps recent observations, estimates corrections of the current calibration from them, applies
/// one only when it lowers the residual, and rolls it back when marks drawn after it are explained
/// worse by it than by the calibration it replaced. Not thread-safe (one caller at a time).
class Corrector {
 public:
  /// Throws std::invalid_argument for invalid settings.
  Corrector(const ProjectorCalibration& initial, const CorrectorSettings& settings);

  /// Adds one frame's marks (drawn with observation.calibration) and updates: drops old
  /// observations, judges a pending correction once enough later marks are in, else estimates
  /// and applies a correction that passes every gate. Returns true when current() changed.
  bool add(const Observation& observation);

  /// The calibration the projection should use now.
  const ProjectorCalibration& current() const { return current_; }
  CorrectorState state() const { return state_; }
  /// Why the state is what it is: the last estimate's outcome, or the judgement of a correction.
  const Outcome& last_outcome() const { return last_outcome_; }
  /// The last estimate (whether applied or not).
  const std::optional<CorrectionResult>& last_estimate() const { return last_estimate_; }
  int corrections_applied() const { return applied_; }
  int rollbacks() const { return rollbacks_; }
  std::size_t window_size() const { return window_.size(); }
  /// While verifying and after a judgement: the RMS (mm) of the later marks with the corrected and
  /// with the replaced calibration.
  double verify_rms_corrected_mm() const { return verify_rms_corrected_mm_; }
  double verify_rms_replaced_mm() const { return verify_rms_replaced_mm_; }

 private:
  void judge_pending();
  void estimate();

  CorrectorSettings settings_;
  ProjectorCalibration current_;
  ProjectorCalibration replaced_;  // the calibration before the pending correction
  double applied_stamp_s_ = 0.0;
  std::deque<Observation> window_;
  CorrectorState state_ = CorrectorState::collecting;
  Outcome last_outcome_;
  std::optional<CorrectionResult> last_estimate_;
  int applied_ = 0;
  int rollbacks_ = 0;
  double verify_rms_corrected_mm_ = 0.0;
  double verify_rms_replaced_mm_ = 0.0;
};

}  // namespace mpar::projection_correction
