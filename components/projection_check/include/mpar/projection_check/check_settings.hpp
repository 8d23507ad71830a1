// SPDX-License-Identifier: Apache-2.0
#pragma once

// What the projection_check node checks and where it writes (issue 14): the surfaces with their
// planned marks (a YAML file, the as-planned geometry), the run's label and outputs, the ground
// truth switch (simulator only) and the motion gate. Middleware-free so the README table and the
// file loader are tested without a node.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/params/param_table.hpp>
#include <mpar/projection_check/marks.hpp>
#include <mpar/projection_check/projected_tag.hpp>

namespace mpar::projection_check {

/// How a surface's camera pixels are taken to the surface.
enum class SurfaceMapping : std::uint8_t {
  homography,  ///< the physical tags' homography (the paper's H_w^c): the surface is the tag map's plane
  ray_cast,    ///< the tracked camera pose's ray meets the planned plane (non-planar scenes, piece by piece)
};

/// "homography" or "ray_cast".
const char* mapping_name(SurfaceMapping mapping);

/// One planar piece of the as-planned surface and the marks planned on it.
struct CheckSurface {
  std::string name;
  SurfaceMapping mapping = SurfaceMapping::homography;
  /// Surface frame: x, y in the plane, z its normal towards the rig. A homography surface is the
  /// tag map's plane, so its transform must be the identity.
  Eigen::Isometry3d T_world_surface = Eigen::Isometry3d::Identity();
  MarkSettings dots;
  bool has_tag = false;  ///< the paper's projected AprilTag on this surface
  ProjectedTagSettings tag;
};

/// Reads a surfaces file:
///   surfaces:
///     - name: wall
///       mapping: homography            # or ray_cast
///       T_world_surface: {translation_m: [0, 0, 0], rotation_rpy_deg: [0, 0, 0]}   # optional, identity
///       dots: {rows: 2, cols: 7, origin_x_m: -0.42, origin_y_m: 0.16, width_m: 0.84, height_m: 0.19, mark_radius_mm:
///       6} projected_tag: {id: 20, centre_x_m: 0.0, centre_y_m: 0.255, edge_m: 0.08}   # optional
/// Rotation R = Rz(yaw) Ry(pitch) Rx(roll) of [roll, pitch, yaw]. Throws std::invalid_argument
/// naming the file, the key and the rule for every violation (unknown key, missing field, a
/// settings rule, a duplicate name, a homography surface that is not the identity).
std::vector<CheckSurface> load_check_surfaces(const std::string& path);
/// The same from YAML text; `source` names it in errors.
std::vector<CheckSurface> parse_check_surfaces(const std::string& text, const std::string& source);

/// The node's own parameters (the schedule is CheckScheduleSettings, the search DetectionSettings,
/// H_w^c WorldMappingSettings, the corrector CorrectorSettings under "correction.").
struct CheckNodeSettings {
  std::string surfaces_file = "params/check/surfaces_wall.yaml";  ///< share-relative or absolute
  std::string tag_map_file = "params/tag_map_wall.yaml";          ///< the physical tags (homography surfaces)
  /// The as-planned model (a BIM parameter file): a mark one of its meshes hides from the
  /// projector is not drawn, one it hides from the camera not measured. Empty: no occlusion test.
  std::string bim_file;
  /// The given calibration from files instead of the latched topics (projector/camera_info and
  /// tf_static camera_frame -> projector_frame), as on the hardware bringup. Empty: the topics.
  std::string projector_info_file;
  std::string extrinsics_file;
  std::string run_label = "run";  ///< the CSV's `run` column (e.g. "given+correction")
  std::string csv_file;           ///< one row per mark per check; empty = none
  std::string report_dir;         ///< the report written when the node stops; empty = none
  /// Simulator only: take the true projector pose (tf world -> <projector_frame><suffix>) and
  /// intrinsics (ground_truth/projector/camera_info) to write the truth columns.
  bool ground_truth = false;
  std::string ground_truth_suffix = "_gt";
  std::string world_frame = "world";
  std::string camera_frame = "camera_optical_frame";        ///< tf_static parent of the projector
  std::string projector_frame = "projector_optical_frame";  ///< tf_static child
  /// Feed the marks to the corrector and publish the corrected calibration.
  bool correction = false;
  /// The rig may move this much between the reference and the marks frame (tracked camera pose);
  /// more: the check is refused (the difference image would show the poster's edges).
  double max_motion_mm = 2.0;
  double max_motion_deg = 0.2;
  /// How long a marks frame waits for its tag detections and pose (node clock) before it is
  /// reported as not measured.
  double measure_timeout_s = 1.0;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projection_check node settings") const;
};

/// The parameter table of CheckNodeSettings.
const params::Table<CheckNodeSettings>& check_node_parameters();

}  // namespace mpar::projection_check
