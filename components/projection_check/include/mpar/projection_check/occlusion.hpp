// SPDX-License-Identifier: Apache-2.0
#pragma once

// Whether a straight line of sight reaches a planned mark (issue 14, "a surface the projector
// cannot reach"): on a piece-wise planar scene a box or a cylinder of the as-planned model can
// stand between the projector (or the camera) and a mark on the floor. The projector's light then
// lands on the box, and the camera would measure the box, not the floor: such a mark is not drawn
// (projector) or not measured (camera), with the mesh in the way named. Plain triangles, so the
// core needs no mesh type. Brute force: meant for tens of marks against a few thousand triangles.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mpar::projection_check {

/// One mesh of the as-planned model as triangles (world metres, 3 corners per triangle).
struct Occluder {
  std::string name;
  std::vector<Eigen::Vector3d> triangle_corners_m;
};

/// The name of the first mesh that the segment from `from_m` to `to_m` passes through more than
/// `tolerance_m` before `to_m` (the mark's own surface meets the segment at its end); nullopt
/// when the line of sight is clear.
std::optional<std::string> blocked_by(const std::vector<Occluder>& occluders, const Eigen::Vector3d& from_m,
                                      const Eigen::Vector3d& to_m, double tolerance_m = 0.005);

}  // namespace mpar::projection_check
