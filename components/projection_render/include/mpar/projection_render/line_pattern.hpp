// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mpar::projection_render {

/// 3D content of the line-pattern mode, in `world` (metres). Each polyline joins consecutive
/// points with straight segments (repeat the first point to close it).
struct LinePattern {
  std::vector<Eigen::Vector3d> points_world_m;
  std::vector<std::vector<Eigen::Vector3d>> polylines_world_m;

  std::size_t segment_count() const;
  bool empty() const { return points_world_m.empty() && polylines_world_m.empty(); }
  /// Every violated rule (non-finite coordinate, polyline with < 2 points), naming the index.
  std::vector<std::string> violations(const std::string& key_prefix = "pattern.") const;
};

/// The paper's grid (§4.2.2.1) on a rectangle of a plane: lines parallel to `x_axis` and
/// `y_axis` every `spacing_m`, centred on `centre_world_m`, spanning `size_m` (along x, y), and a
/// point at every crossing. The axes must be unit length and orthogonal.
/// Throws std::invalid_argument on bad geometry or more than 10000 lines.
LinePattern make_grid_pattern(const Eigen::Vector3d& centre_world_m, const Eigen::Vector3d& x_axis,
                              const Eigen::Vector3d& y_axis, const Eigen::Vector2d& size_m, double spacing_m);

/// Appends the points and polylines of `more` to `pattern`.
void append(LinePattern& pattern, const LinePattern& more);

}  // namespace mpar::projection_render
