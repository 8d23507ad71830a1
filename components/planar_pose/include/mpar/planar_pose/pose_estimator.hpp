// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

#include "mpar/planar_pose/camera_info.hpp"
#include "mpar/planar_pose/tag_map.hpp"

namespace mpar::planar_pose {

enum class PoseMethod {
  homography,  ///< the paper's DLT (eq. 2) + decomposition (eq. 3-5)
  refined,     ///< IPPE + Levenberg-Marquardt on the reprojection error of all corners
};
std::optional<PoseMethod> parse_pose_method(const std::string& name);
const char* to_string(PoseMethod method);

/// Quality gates and solver tuning; the table pose_parameters() gives each one's rule and whether
/// a running node applies a change (live). A result is not usable when a hard gate fails
/// (min_tags, max_rms_px), degraded when a soft one does (min_tags_ok, warn_rms_px, pose jump).
struct PoseSettings {
  std::string method = "refined";        ///< homography | refined
  int min_tags = 1;                      ///< fewer usable tags: insufficient_data
  int min_tags_ok = 2;                   ///< fewer usable tags: degraded
  double max_rms_px = 3.0;               ///< reprojection RMS above: quality_gate
  double warn_rms_px = 1.0;              ///< reprojection RMS above: degraded
  double max_jump_m = 0.05;              ///< camera moved more than this between poses...
  double max_jump_rad = 0.10;            ///< ...or turned more than this...
  double jump_window_s = 0.25;           ///< ...within this time: degraded
  double covariance_min_sigma_px = 0.1;  ///< floor of the residual sigma in the covariance
  /// A detection with a corner closer than this to the image border is rejected (0 = off):
  /// libapriltag decodes tags cut by the border and puts the lost corners on the border.
  double border_margin_px = 4.0;
  double huber_delta_px = 1.0;  ///< refined: Huber threshold on a corner's residual (0 = least squares)
  /// refined: after the robust solve, corners whose residual exceeds max(outlier_min_px,
  /// outlier_factor x the median residual) are rejected and the pose is solved again (0 = off).
  double outlier_factor = 5.0;
  double outlier_min_px = 1.0;

  /// Throws std::invalid_argument listing every violation (table rules and the cross-field
  /// rules), prefixed by `source`.
  void validate(const std::string& source = "planar_pose settings") const;
};

/// The parameter table of PoseSettings: the node's parameters, validate() and the README table
/// come from it. Every field but `method` is live (PoseEstimator::update_live_settings).
const params::Table<PoseSettings>& pose_parameters();

/// One detected tag, corners in raw (distorted) OpenCV pixels, apriltag corner order.
struct TagObservation {
  int id = -1;
  std::string family = "tag36h11";
  std::array<Eigen::Vector2d, 4> corners_px;
};

/// One frame's pose. `outcome`: ok, degraded (a soft gate failed or notes such as rejected tags;
/// the detail lists them, "; "-separated), or why there is no usable pose: invalid_input (tag
/// map not built by make_tag_map), insufficient_data (no or too few tags), degenerate
/// (collinear corners), not_converged (the solver gave no finite pose), quality_gate (camera
/// behind the board, a corner behind the camera, RMS above max_rms_px). An ok outcome may carry
/// notes in its detail (ignored or rejected tags).
struct PoseResult {
  Outcome outcome = Outcome::failure(Code::insufficient_data, "not solved");
  PoseMethod method = PoseMethod::refined;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  /// T_world_camera * T_camera_projector; all NaN when no T_camera_projector was given.
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();
  bool has_projector_pose = false;  ///< false: camera pose only (no camera -> projector extrinsic yet)
  double rms_px = 0.0;              ///< reprojection RMS over the used corners (ideal pixels)
  /// Covariance of [x y z rx ry rz]: camera position in world (m) and a rotation perturbation
  /// about world axes (rad), R = exp([r]x) R_world_camera; sigma^2 (J^T J)^-1.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  int tags_used = 0;
  int corners_used = 0;
  int tags_ignored = 0;                   ///< unknown id, other family, duplicated or non-finite
  std::vector<int> border_rejected_ids;   ///< tags with a corner within border_margin_px of the border
  std::vector<int> outlier_rejected_ids;  ///< tags that lost corners to the residual outlier test
  int corners_rejected = 0;               ///< corners dropped by the outlier test

  /// A pose to use (ok or degraded).
  bool has_pose() const { return outcome.usable(); }
};

/// Single-frame solve, no history. Never throws on bad observations: an outcome that is not usable.
/// Without `T_camera_projector` (nullopt) the result carries the camera pose only.
PoseResult solve_pose(const TagMap& map, const CameraInfo& camera,
                      const std::optional<Eigen::Isometry3d>& T_camera_projector,
                      const std::vector<TagObservation>& observations, PoseMethod method, const PoseSettings& settings);

/// solve_pose plus the pose-jump check against the previous pose.
class PoseEstimator {
 public:
  /// Throws std::invalid_argument for invalid settings or camera. Without `T_camera_projector`
  /// it estimates the camera pose only until set_T_camera_projector.
  PoseEstimator(TagMap map, CameraInfo camera, std::optional<Eigen::Isometry3d> T_camera_projector,
                PoseSettings settings);

  PoseResult estimate(const std::vector<TagObservation>& observations, double stamp_s);
  void reset() { have_previous_ = false; }
  /// The rig extrinsic became known (or changed). Throws std::invalid_argument if not finite.
  void set_T_camera_projector(const Eigen::Isometry3d& T_camera_projector);
  bool has_T_camera_projector() const { return T_camera_projector_.has_value(); }

  /// Applies every setting but `method` from the next frame on. Throws std::invalid_argument if
  /// `settings` is invalid or changes `method` (and leaves this estimator unchanged).
  void update_live_settings(const PoseSettings& settings);
  const PoseSettings& settings() const { return settings_; }

  const TagMap& tag_map() const { return map_; }
  const CameraInfo& camera() const { return camera_; }
  PoseMethod method() const { return method_; }

 private:
  TagMap map_;
  CameraInfo camera_;
  std::optional<Eigen::Isometry3d> T_camera_projector_;
  PoseSettings settings_;
  PoseMethod method_;
  bool have_previous_ = false;
  double previous_stamp_s_ = 0.0;
  Eigen::Isometry3d previous_T_world_camera_ = Eigen::Isometry3d::Identity();
};

}  // namespace mpar::planar_pose
