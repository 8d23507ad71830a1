// SPDX-License-Identifier: Apache-2.0
// Lines of sight against the as-planned model: a box between the projector and a floor mark
// blocks it, the mark's own floor does not, and a segment passing beside or above the box is clear.
#include <gtest/gtest.h>

#include <mpar/projection_check/occlusion.hpp>

namespace mpar::projection_check {
namespace {

// An axis-aligned box as 12 triangles.
Occluder box(const std::string& name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Occluder o;
  o.name = name;
  auto corner = [&](int i) {
    return Eigen::Vector3d((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  };
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    for (int t : {0, 2}) {
      o.triangle_corners_m.push_back(corner(f[0]));
      o.triangle_corners_m.push_back(corner(f[t == 0 ? 1 : 2]));
      o.triangle_corners_m.push_back(corner(f[t == 0 ? 2 : 3]));
    }
  }
  return o;
}

Occluder floor_plane() {
  Occluder o;
  o.name = "floor";
  o.triangle_corners_m = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
  return o;
}

TEST(Occlusion, ABoxBetweenBlocksTheMarkItsOwnSurfaceDoesNot) {
  const std::vector<Occluder> model = {floor_plane(), box("box_large", {0.2, -0.1, 0.0}, {0.4, 0.1, 0.2})};
  const Eigen::Vector3d projector(1.0, 0.0, 0.7);
  // Behind the box as seen from the projector: the segment dips under the box top (z 0.2) at x 0.4.
  const auto hidden = blocked_by(model, projector, {0.0, 0.0, 0.0});
  ASSERT_TRUE(hidden.has_value());
  EXPECT_EQ(*hidden, "box_large");
  // In front of the box: only the floor itself, at the segment's end.
  EXPECT_FALSE(blocked_by(model, projector, {0.6, 0.0, 0.0}).has_value());
  // Beside the box.
  EXPECT_FALSE(blocked_by(model, projector, {0.0, 0.5, 0.0}).has_value());
  // A segment ending on the box top is not blocked by the box (its own surface).
  EXPECT_FALSE(blocked_by(model, projector, {0.3, 0.0, 0.2}).has_value());
  // Nothing to test against: clear.
  EXPECT_FALSE(blocked_by({}, projector, {0.0, 0.0, 0.0}).has_value());
}

}  // namespace
}  // namespace mpar::projection_check
