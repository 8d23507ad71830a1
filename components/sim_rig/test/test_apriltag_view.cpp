// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/sim_rig.hpp>

#include "apriltag_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <map>

namespace mpar::sim_rig {
namespace {

using test::detect_tag36h11;
using test::Detection;

// Noise-free 1280x720 views of the poster: apriltag's corners minus 0.5 px (its pixel centres sit
// at +0.5 from OpenCV's) match the projected ground-truth corners, in apriltag's corner order.
TEST(AprilTagView, DetectedCornersMatchProjectedGroundTruth) {
  const std::vector<Eigen::Isometry3d> poses = {
      render::look_at({0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}, {0, 1, 0}),
      render::look_at({0.55, 0.1, 1.05}, {0.02, -0.01, 0.0}, {0, 1, 0}),         // ~28° oblique
      render::look_at({-0.45, -0.25, 1.2}, {0.0, 0.0, 0.0}, {0.26, 0.97, 0.0}),  // rolled
      render::look_at({0.1, 0.3, 0.75}, {0.0, 0.0, 0.0}, {0, 1, 0}),
  };
  RigDescription rig = test::with_fixed_poses(test::noise_free_rig(), TrajectoryAnchor::camera, poses);
  rig.lighting.ambient = 0.9;
  SimRig sim(load_scene(test::params_file("scene_planar_wall.yaml")), rig);
  const auto tags = sim.tag_map();
  const auto& K = sim.rig().truth.rgb_camera;
  Eigen::Vector2d offset_sum = Eigen::Vector2d::Zero();
  int corners = 0;
  double worst_px = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const SimFrame f = sim.step(static_cast<double>(i) + 0.5);
    ASSERT_EQ(f.image_bgr.size(), cv::Size(1280, 720));
    const auto detections = detect_tag36h11(f.image_bgr);
    EXPECT_EQ(detections.size(), 14U) << "pose " << i;
    const Eigen::Isometry3d T_camera_world = f.T_world_camera.inverse();
    double pose_worst = 0.0;
    for (const Detection& d : detections) {
      ASSERT_EQ(tags.count(d.id), 1U) << "unexpected id " << d.id;
      const TagCorners& world = tags.at(d.id);
      for (int k = 0; k < 4; ++k) {
        const auto truth = render::project(K, T_camera_world * world[static_cast<std::size_t>(k)]);
        ASSERT_TRUE(truth.has_value());
        offset_sum += d.corners[k] - *truth;
        ++corners;
        const double err = (d.corners[k] - Eigen::Vector2d(0.5, 0.5) - *truth).norm();
        worst_px = std::max(worst_px, err);
        pose_worst = std::max(pose_worst, err);
        EXPECT_LT(err, 0.3) << "pose " << i << " tag " << d.id << " corner " << k;
      }
    }
    std::printf("pose %zu: %zu tags, worst corner error %.3f px\n", i, detections.size(), pose_worst);
  }
  ASSERT_GT(corners, 4 * 14 * 3);
  const Eigen::Vector2d mean_offset = offset_sum / corners;
  std::printf("apriltag corners: mean raw offset (%.3f, %.3f) px, worst error after -0.5: %.3f px over %d corners\n",
              mean_offset.x(), mean_offset.y(), worst_px, corners);
  EXPECT_NEAR(mean_offset.x(), 0.5, 0.1);
  EXPECT_NEAR(mean_offset.y(), 0.5, 0.1);
}

}  // namespace
}  // namespace mpar::sim_rig
