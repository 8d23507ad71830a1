// SPDX-License-Identifier: Apache-2.0
#include <mpar/renderer/renderer.hpp>

#include "render_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace mpar::render {
namespace {

using test::dark_centroid;

struct MarkCase {
  Eigen::Vector3d mark;    // world point at the centre of the printed spot (on the wall z = 0)
  Eigen::Vector3d eye;     // camera position
  Eigen::Vector3d target;  // camera looks here
};

const std::vector<MarkCase>& mark_cases() {
  static const std::vector<MarkCase> cases = {
      {{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}},
      {{0.12, -0.07, 0.0}, {0.45, 0.2, 0.95}, {0.0, 0.05, 0.0}},
      {{-0.21, 0.11, 0.0}, {-0.5, -0.3, 1.25}, {0.05, -0.02, 0.0}},
      {{0.05, 0.16, 0.0}, {0.2, 0.55, 0.75}, {-0.03, 0.0, 0.0}},
      {{-0.08, -0.13, 0.0}, {-0.7, 0.1, 0.8}, {0.0, 0.0, 0.0}},
  };
  return cases;
}

Renderer& shared_renderer() {
  static std::unique_ptr<Renderer> renderer = [] {
    auto owned = std::make_unique<Renderer>();
    Renderer& r = *owned;
    Mesh wall = make_rectangle("wall", {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3.0, 2.0});
    r.add_mesh(wall);
    for (std::size_t i = 0; i < mark_cases().size(); ++i) {
      Mesh mark = make_rectangle("mark", mark_cases()[i].mark, {1, 0, 0}, {0, 1, 0}, {0.05, 0.05});
      mark.texture_bgr = test::gaussian_spot_texture(512, 512.0 * 0.003 / 0.05);
      mark.decal_layer = 1;
      r.add_mesh(mark);
    }
    return owned;
  }();
  return *renderer;
}

void expect_marks_where_predicted(const PinholeIntrinsics& k, int half_window) {
  Renderer& r = shared_renderer();
  r.set_projector_enabled(false);
  Lighting light;
  light.ambient = 0.8;
  for (const MarkCase& c : mark_cases()) {
    const Eigen::Isometry3d T_camera_world = look_at(c.eye, c.target, {0, 1, 0}).inverse();
    const RenderOutput out = r.render(k, T_camera_world, light, true, false);
    ASSERT_EQ(out.colour_bgr.size(), cv::Size(k.width, k.height));
    const auto predicted = project(k, T_camera_world * c.mark);
    ASSERT_TRUE(predicted.has_value());
    const auto measured = dark_centroid(out.colour_bgr, {predicted->x(), predicted->y()}, half_window);
    ASSERT_TRUE(measured.has_value());
    EXPECT_NEAR(measured->x, predicted->x(), 0.05) << "eye " << c.eye.transpose();
    EXPECT_NEAR(measured->y, predicted->y(), 0.05) << "eye " << c.eye.transpose();
    std::printf("%dx%d eye (%.2f %.2f %.2f): centroid error (%+.4f, %+.4f) px\n", k.width, k.height, c.eye.x(),
                c.eye.y(), c.eye.z(), measured->x - predicted->x(), measured->y - predicted->y());
  }
}

TEST(RenderGeometry, MarkAppearsWhereKRtPredictsRgbCamera) { expect_marks_where_predicted(test::rgb_intrinsics(), 16); }

TEST(RenderGeometry, MarkAppearsWhereKRtPredictsDepthCamera) {
  expect_marks_where_predicted(test::depth_intrinsics(), 9);
}

TEST(RenderGeometry, DepthIsMetricZOnTiltedPlaneAndNanOffIt) {
  Renderer& r = shared_renderer();
  const PinholeIntrinsics k = test::depth_intrinsics();
  // Oblique view that sees past the wall's right edge (x = 1.5 m) so "no return" pixels exist.
  const Eigen::Isometry3d T_world_camera = look_at({0.9, 0.2, 1.1}, {1.4, 0.0, 0.0}, {0, 1, 0});
  const RenderOutput out = r.render(k, T_world_camera.inverse(), Lighting{}, false, true);
  ASSERT_TRUE(out.colour_bgr.empty());
  ASSERT_EQ(out.depth_m.type(), CV_32F);
  int hits = 0;
  int misses = 0;
  double worst_m = 0.0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float z = out.depth_m.at<float>(v, u);
      const Eigen::Vector3d ray = pixel_ray(k, Eigen::Vector2d(u, v));
      const Eigen::Vector3d dir_world = T_world_camera.linear() * ray;
      const double t = -T_world_camera.translation().z() / dir_world.z();
      const Eigen::Vector3d on_plane = T_world_camera.translation() + t * dir_world;
      const bool expect_hit = t > 0 && std::abs(on_plane.x()) < 1.5 && std::abs(on_plane.y()) < 1.0;
      const bool near_edge = std::abs(std::abs(on_plane.x()) - 1.5) < 0.01;
      if (near_edge) continue;
      if (!expect_hit) {
        EXPECT_TRUE(std::isnan(z)) << u << "," << v;
        ++misses;
        continue;
      }
      ASSERT_FALSE(std::isnan(z)) << u << "," << v;
      ++hits;
      const Eigen::Vector3d p_camera((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      worst_m = std::max(worst_m, std::abs((T_world_camera * p_camera).z()));
    }
  }
  EXPECT_GT(hits, 100000);
  EXPECT_GT(misses, 1000);
  EXPECT_LT(worst_m, 2e-5) << "back-projected depth pixels must lie on the wall plane";
}

TEST(RenderGeometry, RejectsBadMeshesAndIntrinsics) {
  Renderer& r = shared_renderer();
  Mesh bad = make_rectangle("bad", {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1});
  bad.indices.push_back(99);
  bad.indices.push_back(0);
  bad.indices.push_back(1);
  EXPECT_THROW(r.add_mesh(bad), std::invalid_argument);
  PinholeIntrinsics k = test::rgb_intrinsics();
  k.fy = -1.0;
  EXPECT_THROW(r.render(k, Eigen::Isometry3d::Identity(), Lighting{}, true, true), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::render
