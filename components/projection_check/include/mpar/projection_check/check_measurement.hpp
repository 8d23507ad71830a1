// SPDX-License-Identifier: Apache-2.0
#pragma once

// One check from drawing to numbers (issue 14, "Measurement"): the marks of every surface drawn
// into the projector image for the pose and calibration the projection uses, then found in the
// camera frame that shows them (against the dark reference frame), taken to the surface (the
// tags' homography or the tracked camera's ray) and compared with where they were planned, with
// the simulator's ground truth beside it when given. Middleware-free: the node converts messages
// and calls these two functions.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/apriltag_detector/detector.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/planar_pose/tag_map.hpp>
#include <mpar/projection_check/check_record.hpp>
#include <mpar/projection_check/check_settings.hpp>
#include <mpar/projection_check/mark_detection.hpp>
#include <mpar/projection_check/occlusion.hpp>
#include <mpar/projection_check/projected_tag.hpp>
#include <mpar/projection_check/surface_mapping.hpp>
#include <mpar/projection_check/world_mapping.hpp>

namespace mpar::projection_check {

/// The marks frame as drawn, and what it was drawn with.
struct CheckDrawing {
  cv::Mat image;  ///< mono8, projector size: black, the marks lit
  /// One per planned mark (every surface's dots, then its tag corners): planned, drawn or why
  /// not ("unreachable"), projector pixel, the view of its surface.
  std::vector<MarkRecord> marks;
  PinholePx K_projector;
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();
};

/// Draws every surface's marks for the projector at `T_world_projector` with intrinsics
/// `K_projector` into an image of `projector_size`. Never throws on geometry (a surface seen from
/// behind or out of reach gives its marks a reason); throws std::invalid_argument for an empty size.
/// A dot that a mesh of `occluders` hides from the projector is not drawn (its light would land on
/// that mesh), with the mesh named.
CheckDrawing draw_check(const std::vector<CheckSurface>& surfaces, const PinholePx& K_projector,
                        const Eigen::Isometry3d& T_world_projector, cv::Size projector_size,
                        const std::vector<Occluder>& occluders = {});

/// The simulator's truth for the marks frame: the true projector.
struct ProjectorTruth {
  PinholePx K_projector;
  Eigen::Isometry3d T_world_projector = Eigen::Isometry3d::Identity();
};

/// What the camera saw and what the tracking said about it.
struct CheckObservation {
  cv::Mat reference;  ///< camera frame that showed the dark frame (mono8 or bgr8)
  cv::Mat marks;      ///< camera frame that showed the marks (same size and type)
  planar_pose::CameraInfo camera;
  std::vector<apriltag::Detection> detections;                                 ///< physical tags in the marks frame
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();            ///< tracked, marks frame
  Eigen::Isometry3d T_world_camera_reference = Eigen::Isometry3d::Identity();  ///< tracked, reference frame
  std::optional<ProjectorTruth> truth;                                         ///< simulator only
};

/// The gates of a measurement.
struct MeasureSettings {
  DetectionSettings detection;
  WorldMappingSettings mapping;
  apriltag::DetectorSettings tag_detector;
  double max_motion_mm = 2.0;
  double max_motion_deg = 0.2;
};

/// The projected tag's detector of each surface that has one, by surface name (building one costs
/// the family's decode table: the node keeps them). A surface without an entry builds one per call.
using TagDetectors = std::map<std::string, std::unique_ptr<ProjectedTagDetector>>;

/// Finds, maps and compares every drawn mark. The record's marks are the drawing's, in its order,
/// each with its outcome; outcome ok when at least one was measured. A dot that a mesh of
/// `occluders` hides from the camera is not measured. Never throws on data.
CheckRecord measure_check(const std::vector<CheckSurface>& surfaces, const planar_pose::TagMap& tag_map,
                          const CheckDrawing& drawing, const CheckObservation& seen, const MeasureSettings& settings,
                          const TagDetectors& tag_detectors = {}, const std::vector<Occluder>& occluders = {});

}  // namespace mpar::projection_check
