// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>

#include "test_support.hpp"

#include <gtest/gtest.h>

namespace mpar::sim_rig {
namespace {

SceneDescription primitives_scene() {
  SceneDescription s;
  s.name = "primitives";
  PlaneItem wall;
  wall.name = "wall";
  wall.size_m = {4.0, 4.0};
  s.planes.push_back(wall);
  BoxItem box;
  box.name = "box";
  box.centre_m = {1.0, 0.0, 0.5};
  box.size_m = {0.2, 0.4, 0.6};
  box.rotation_rpy_deg = {0.0, 0.0, 90.0};  // x extent 0.4, y extent 0.2 in world
  s.boxes.push_back(box);
  CylinderItem cyl;
  cyl.name = "cylinder";
  cyl.base_centre_m = {-1.0, 0.0, 0.0};
  cyl.axis = {0.0, 0.0, 1.0};
  cyl.radius_m = 0.1;
  cyl.height_m = 0.3;
  s.cylinders.push_back(cyl);
  return s;
}

TEST(RayCaster, HitsPlaneBoxAndCylinderExactly) {
  const RayCaster caster(primitives_scene());
  const auto wall = caster.cast({0.3, -0.2, 2.0}, {0.0, 0.0, -1.0});
  ASSERT_TRUE(wall.has_value());
  EXPECT_EQ(wall->surface, "wall");
  EXPECT_NEAR((wall->point_world - Eigen::Vector3d(0.3, -0.2, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(wall->distance_m, 2.0, 1e-12);
  // Box top face at z = 0.8; from the side the x face at 1.0 - 0.2 = 0.8.
  const auto top = caster.cast({1.05, 0.05, 2.0}, {0.0, 0.0, -1.0});
  ASSERT_TRUE(top.has_value());
  EXPECT_EQ(top->surface, "box");
  EXPECT_NEAR(top->point_world.z(), 0.8, 1e-12);
  const auto side = caster.cast({0.0, 0.0, 0.5}, {1.0, 0.0, 0.0});
  ASSERT_TRUE(side.has_value());
  EXPECT_NEAR(side->point_world.x(), 0.8, 1e-12);
  // Cylinder side from +x, cap from above.
  const auto cside = caster.cast({0.0, 0.0, 0.15}, {-1.0, 0.0, 0.0});
  ASSERT_TRUE(cside.has_value());
  EXPECT_EQ(cside->surface, "cylinder");
  EXPECT_NEAR(cside->point_world.x(), -0.9, 1e-12);
  const auto cap = caster.cast({-1.05, 0.0, 1.0}, {0.0, 0.0, -1.0});
  ASSERT_TRUE(cap.has_value());
  EXPECT_NEAR(cap->point_world.z(), 0.3, 1e-12);
  // Past the wall's edge: nothing.
  EXPECT_FALSE(caster.cast({2.5, 0.0, 1.0}, {0.0, 0.0, -1.0}).has_value());
  EXPECT_FALSE(caster.cast({0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}).has_value());
}

TEST(RayCaster, ProjectorPixelGroundTruthProjectsBackToThePixel) {
  const RayCaster caster(primitives_scene());
  render::PinholeIntrinsics kp{1536.0, 1536.0, 960.0, 880.0, 1920, 1080, 0.1, 10.0};
  const Eigen::Isometry3d T_world_projector = render::look_at({0.2, -0.5, 1.6}, {0.0, 0.2, 0.0}, {0, 0, 1});
  for (const Eigen::Vector2d& uv :
       {Eigen::Vector2d(960.0, 880.0), Eigen::Vector2d(12.5, 40.25), Eigen::Vector2d(1900.0, 1070.0)}) {
    const auto p = projector_pixel_to_world(caster, kp, T_world_projector, uv);
    ASSERT_TRUE(p.has_value());
    const auto back = render::project(kp, T_world_projector.inverse() * *p);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR((*back - uv).norm(), 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace mpar::sim_rig
