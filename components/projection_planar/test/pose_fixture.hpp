// SPDX-License-Identifier: Apache-2.0
#pragma once
// The projector pose the generator tests share: valid, 1.2 m in front of the wall, looking at it.

#include "mpar/projection_planar/generator.hpp"

namespace mpar::projection_planar::test {

/// A valid pose at `stamp_s`: optical z = -world z, y down = -world y, 1.2 m from the wall.
inline PoseInput pose_facing_wall(double stamp_s) {
  PoseInput p;
  p.valid = true;
  p.stamp_s = stamp_s;
  p.outcome = Outcome::success();
  p.T_world_projector.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  p.T_world_projector.translation() = Eigen::Vector3d(0, 0, 1.2);
  return p;
}

}  // namespace mpar::projection_planar::test
