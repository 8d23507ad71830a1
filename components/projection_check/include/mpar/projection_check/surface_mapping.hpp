// SPDX-License-Identifier: Apache-2.0
#pragma once

// Marks on planar surfaces placed anywhere in the world (issue 14, "Measurement", non-planar case):
// the surface -> projector homography of a tracked projector pose, the mapping of camera pixels to a
// surface by casting the camera ray through the tracked camera pose onto the BIM surface's plane,
// where the true projector's light lands (the simulator's ground truth), how the projector sees a
// surface (distance and angle, the sweep's coordinates), and one projector image with the marks of
// several surfaces (the corner). Middleware-free.
//
// Frames: world is the tracking's world (the wall's tag board for the planar scene, the corner's
// floor corner for experiment 4). A surface is a planar piece with frame T_world_surface: x, y in the
// plane, z its normal towards the rig side; marks are planned in surface coordinates (x, y metres,
// z = 0). Camera and projector frames are optical (x right, y down, z forward); T_a_b maps b
// coordinates into a; pixels follow OpenCV (integer = pixel centre).

#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/outcome/outcome.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/projection_check/mark_detection.hpp>
#include <mpar/projection_check/marks.hpp>
#include <mpar/projection_check/world_mapping.hpp>

namespace mpar::projection_check {

/// Pinhole intrinsics without distortion (the projectors here have none), OpenCV pixel convention.
struct PinholePx {
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;

  /// The 3x3 camera matrix [fx 0 cx; 0 fy cy; 0 0 1].
  Eigen::Matrix3d matrix() const;
};

/// fx, fy, cx, cy of a camera_info's K (its skew and distortion are not carried over).
PinholePx pinhole_of(const planar_pose::CameraInfo& info);

/// The homography surface (x, y metres, z = 0) -> projector px: K [r1 r2 t] of
/// T_projector_surface = T_world_projector^-1 T_world_surface. Its third row gives the depth of the
/// point in the projector (positive in front). Non-finite poses give a non-finite matrix (render_marks
/// refuses it).
Eigen::Matrix3d projector_from_surface(const PinholePx& K_projector, const Eigen::Isometry3d& T_world_projector,
                                       const Eigen::Isometry3d& T_world_surface);

/// Maps each detected mark (distorted camera px) through the tags' homography and subtracts its
/// planned position (surface metres), as the MarkLayout overload in world_mapping.hpp does, for any
/// list of planned points (the dots of a layout, the corners of a projected tag). `index` is the
/// position in the list. `detected` must have the size of `planned_surface_m` (else
/// std::invalid_argument). Outcomes: the detection's if it is not usable; not_initialised if the
/// homography is not usable; invalid_input if the point maps to infinity.
std::vector<MarkError> mark_errors(const std::vector<Eigen::Vector2d>& planned_surface_m,
                                   const std::vector<DetectedMark>& detected, const SurfaceHomography& homography,
                                   const planar_pose::CameraInfo& camera);

/// The non-planar mapping: each detected mark (distorted camera px) is undistorted with `camera`,
/// its ray is cast from the camera centre (T_world_camera, the tracked pose) and intersected with
/// the plane z = 0 of T_world_surface (the BIM surface); the error is measured - planned in the
/// surface's x and y (mm). The ray is K^-1 of the ideal pixel (camera_info's R, the rectification,
/// is taken as the identity: a monocular camera). A pose off by d along the normal moves a mark by
/// about d tan(incidence): the tracked pose's accuracy is part of what this measures. `detected` must have the size of
/// `planned_surface_m` (else std::invalid_argument). Outcomes per mark, first rule that applies:
/// - the detection's own outcome when it is not usable (never a zero error);
/// - invalid_input: a pose is not finite or not rigid, or `camera` is invalid;
/// - insufficient_data: the camera is on the back side of the surface ("surface faces away from the
///   camera": the marks on its front cannot be what it sees);
/// - invalid_input: the ray is parallel to the surface plane (the mark maps to infinity);
/// - insufficient_data: the plane is met behind the camera along the ray;
/// - else the detection's outcome (ok or degraded).
std::vector<MarkError> mark_errors_ray_cast(const std::vector<Eigen::Vector2d>& planned_surface_m,
                                            const std::vector<DetectedMark>& detected,
                                            const planar_pose::CameraInfo& camera,
                                            const Eigen::Isometry3d& T_world_camera,
                                            const Eigen::Isometry3d& T_world_surface);

/// Where the true projector's light through `projector_px` (the pixel a mark was drawn at) meets the
/// surface plane, in surface x, y (metres): the simulator's ground truth of a mark. nullopt when the
/// ray is parallel to the plane, meets it behind the projector, the projector is on the surface's
/// back side (its light cannot reach the front the marks are planned on), or an input is not finite.
std::optional<Eigen::Vector2d> landed_on_surface(const PinholePx& K_projector_true,
                                                 const Eigen::Isometry3d& T_world_projector_true,
                                                 const Eigen::Vector2d& projector_px,
                                                 const Eigen::Isometry3d& T_world_surface);

/// How the projector sees a surface: the CSV's distance_m and angle_deg.
struct SurfaceView {
  /// ok; insufficient_data: the optical axis does not meet the plane in front of the projector, or
  /// the projector is on the surface's back side; invalid_input: a pose is not finite.
  /// The figures are 0 when not ok.
  Outcome outcome;
  /// Projector centre to the plane along its optical axis (+z), metres.
  double distance_m = 0.0;
  /// Signed angle between the reversed optical axis and the surface normal about the surface's y
  /// axis (the axis' component along y is ignored), degrees; positive when the projector sits on
  /// the surface's +x side. A look-at sweep about the surface's y axis gives its angles back.
  double angle_deg = 0.0;
};
SurfaceView view_of_surface(const Eigen::Isometry3d& T_world_projector, const Eigen::Isometry3d& T_world_surface);

/// One surface's planned marks and where the surface is.
struct SurfaceMarks {
  MarkLayout layout;
  Eigen::Isometry3d T_world_surface = Eigen::Isometry3d::Identity();
};

/// Draws the marks of several surfaces into one projector image (mono8): each layout through
/// render_marks with projector_from_surface, combined by the per-pixel maximum. `marks` holds every
/// surface's RenderedMark in turn (surfaces[0]'s layout order first, then surfaces[1]'s, ...).
/// A surface whose front the projector cannot see (its centre on the back side or in the plane)
/// draws nothing and its marks are insufficient_data "surface faces away from the projector"; so
/// does one whose layout centre is behind the projector ("behind the projector"); a non-finite pose
/// gives invalid_input marks. Within a drawn surface render_marks' own outcomes apply. Occlusion of one surface by
/// another is not modelled. Throws std::invalid_argument for an empty projector size.
MarkImage render_marks_on_surfaces(const std::vector<SurfaceMarks>& surfaces, const PinholePx& K_projector,
                                   const Eigen::Isometry3d& T_world_projector, cv::Size projector_size_px);

}  // namespace mpar::projection_check
