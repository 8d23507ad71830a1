// SPDX-License-Identifier: Apache-2.0
#pragma once
// Distance and viewing-angle buckets of the true projector pose, for the tables per sweep step.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/params/param_table.hpp>

namespace mpar::projection_evaluator {

/// The sweep's geometry (all in `world`): distance of the true projector from `target_world_m`,
/// and its viewing angle about `up_world` from `-normal_world` (the board's normal pointing
/// towards the rig). Bucket widths set the rounding of the table rows.
struct BucketSettings {
  Eigen::Vector3d target_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitZ();  ///< any length; only its part across up_world counts
  Eigen::Vector3d up_world = Eigen::Vector3d::UnitY();      ///< any length
  double distance_width_cm = 10.0;
  double angle_width_deg = 5.0;

  /// Every rule `bucket_parameters()` states that these settings break, then the cross-field
  /// rule (normal and up non-zero, finite and not parallel), each prefixed with `prefix`.
  std::vector<std::string> violations(const std::string& prefix = "") const;
  /// Throws std::invalid_argument listing every violation, after `source` (a node or a file).
  void validate(const std::string& source = "") const;
};

/// The parameter table of BucketSettings (the node declares it with the prefix "bucket_").
const params::Table<BucketSettings>& bucket_parameters();

/// The bucket one true projector pose falls into.
struct ViewBucket {
  double distance_cm = 0.0;    ///< centre of the distance bucket, e.g. 100
  double angle_deg = 0.0;      ///< centre of the angle bucket, e.g. -20 (never -0)
  std::string distance_label;  ///< "100cm"
  std::string angle_label;     ///< "-20deg", "+0deg"
};

/// Centre of the bucket of width `width` that `value` falls into: buckets are centred on the
/// multiples of `width`, and a value exactly half-way goes to the bucket farther from zero
/// (95 cm -> 100 cm, -2.5 deg -> -5 deg).
double bucket_centre(double value, double width);

/// Maps a true projector pose to its distance and angle bucket.
class ViewBucketing {
 public:
  /// Throws std::invalid_argument when settings.validate() does (normal_world or up_world zero,
  /// not finite or parallel: no angle about up_world; a bucket width not > 0).
  explicit ViewBucketing(const BucketSettings& settings);

  /// Distance: |t_world_projector - target|. Angle: atan2 of the projector's viewing direction
  /// (its optical z axis) against the horizontal normal, positive towards up × normal (for the
  /// planar wall, a projector to the right of the board looking at it has a positive angle).
  ViewBucket bucket_of(const Eigen::Isometry3d& T_world_projector) const;

 private:
  BucketSettings settings_;
  Eigen::Vector3d normal_horizontal_world_;  ///< normal_world without its part along up (unit)
  Eigen::Vector3d right_world_;              ///< up × normal_horizontal (unit)
};

}  // namespace mpar::projection_evaluator
