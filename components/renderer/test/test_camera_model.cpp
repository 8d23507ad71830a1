// SPDX-License-Identifier: Apache-2.0
#include <mpar/renderer/camera_model.hpp>

#include <gtest/gtest.h>

namespace mpar::render {
namespace {

PinholeIntrinsics rgb() {
  PinholeIntrinsics k;
  k.fx = 910.0;
  k.fy = 905.0;
  k.cx = 641.3;
  k.cy = 362.7;
  k.width = 1280;
  k.height = 720;
  k.near_m = 0.1;
  k.far_m = 10.0;
  return k;
}

TEST(CameraModel, ProjectAndRayAreInverse) {
  const PinholeIntrinsics k = rgb();
  const Eigen::Vector2d uv(100.25, 600.75);
  const Eigen::Vector3d ray = pixel_ray(k, uv);
  const auto back = project(k, 2.5 * ray);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR((*back - uv).norm(), 0.0, 1e-9);
  EXPECT_FALSE(project(k, Eigen::Vector3d(0.1, 0.1, -1.0)).has_value());
}

TEST(CameraModel, ClipMatrixMapsOpenCvPixelCentresToGlWindowCentres) {
  const PinholeIntrinsics k = rgb();
  const Eigen::Matrix4d clip = gl_clip_from_camera(k);
  for (const Eigen::Vector2d& uv :
       {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1279.0, 719.0), Eigen::Vector2d(10.5, 3.25)}) {
    const Eigen::Vector3d p = 3.0 * pixel_ray(k, uv);
    const Eigen::Vector4d c = clip * p.homogeneous();
    const double window_x = (c.x() / c.w() * 0.5 + 0.5) * k.width;
    const double window_y = (c.y() / c.w() * 0.5 + 0.5) * k.height;
    // OpenCV pixel i is GL window pixel i, whose centre is at i + 0.5.
    EXPECT_NEAR(window_x, uv.x() + 0.5, 1e-9);
    EXPECT_NEAR(window_y, uv.y() + 0.5, 1e-9);
  }
  const Eigen::Vector4d n = clip * Eigen::Vector4d(0, 0, k.near_m, 1);
  const Eigen::Vector4d f = clip * Eigen::Vector4d(0, 0, k.far_m, 1);
  EXPECT_NEAR(n.z() / n.w(), -1.0, 1e-12);
  EXPECT_NEAR(f.z() / f.w(), 1.0, 1e-12);
}

TEST(CameraModel, ViolationsNameKeyAndRule) {
  PinholeIntrinsics k = rgb();
  k.fx = -3.0;
  k.width = 0;
  k.far_m = 0.05;
  const auto v = k.violations("rgb_camera.");
  ASSERT_EQ(v.size(), 3U);
  EXPECT_NE(v[0].find("rgb_camera.fx"), std::string::npos);
  EXPECT_NE(v[0].find("> 0"), std::string::npos);
  EXPECT_NE(v[1].find("rgb_camera.width"), std::string::npos);
  EXPECT_NE(v[2].find("rgb_camera.far_m"), std::string::npos);
}

TEST(CameraModel, LookAtGivesOpticalFrame) {
  const Eigen::Isometry3d T = look_at({0, 0, 2}, {0, 0, 0}, {0, 1, 0});
  EXPECT_NEAR((T.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((T.linear().col(1) - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((T.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_THROW(look_at({0, 0, 0}, {0, 0, 0}, {0, 1, 0}), std::invalid_argument);
  EXPECT_THROW(look_at({0, 0, 1}, {0, 0, 0}, {0, 0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::render
