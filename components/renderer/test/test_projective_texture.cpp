// SPDX-License-Identifier: Apache-2.0
#include <mpar/renderer/renderer.hpp>

#include "render_test_support.hpp"

#include <gtest/gtest.h>

namespace mpar::render {
namespace {

PinholeIntrinsics projector_intrinsics() {
  PinholeIntrinsics k;
  k.fx = 1450.0;
  k.fy = 1450.0;
  k.cx = 959.5;
  k.cy = 810.0;
  k.width = 1920;
  k.height = 1080;
  k.near_m = 0.1;
  k.far_m = 10.0;
  return k;
}

Eigen::Vector3d on_wall(const Eigen::Isometry3d& T_world_frame, const PinholeIntrinsics& k, Eigen::Vector2d uv) {
  const Eigen::Vector3d d = T_world_frame.linear() * pixel_ray(k, uv);
  const double t = -T_world_frame.translation().z() / d.z();
  return T_world_frame.translation() + t * d;
}

class ProjectiveTexture : public ::testing::Test {
 protected:
  void SetUp() override {
    Mesh wall = make_rectangle("wall", {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {4.0, 3.0});
    wall.albedo_rgb = {0.5F, 0.5F, 0.5F};
    renderer_.add_mesh(wall);
    renderer_.set_projector_pose(kp_, T_world_projector_.inverse());
  }
  Renderer renderer_;
  PinholeIntrinsics kp_ = projector_intrinsics();
  PinholeIntrinsics kc_ = test::rgb_intrinsics();
  Eigen::Isometry3d T_world_projector_ = look_at({0.25, -0.1, 1.1}, {0.1, 0.05, 0.0}, {0, 1, 0});
  Eigen::Isometry3d T_world_camera_ = look_at({-0.2, 0.15, 1.3}, {0.0, 0.0, 0.0}, {0, 1, 0});
};

TEST_F(ProjectiveTexture, WhiteSquareLightsTheWallWherePredicted) {
  Lighting light;
  light.ambient = 0.0;
  light.projector_brightness = 1.0;
  for (const Eigen::Vector2d& square_centre :
       {Eigen::Vector2d(960.0, 540.0), Eigen::Vector2d(420.0, 560.0), Eigen::Vector2d(1500.0, 850.0)}) {
    cv::Mat frame(kp_.height, kp_.width, CV_8UC3, cv::Scalar::all(0));
    const int half = 6;
    frame(cv::Rect(static_cast<int>(square_centre.x()) - half, static_cast<int>(square_centre.y()) - half, 2 * half + 1,
                   2 * half + 1))
        .setTo(cv::Scalar::all(255));
    renderer_.set_projector_image(frame);
    const RenderOutput out = renderer_.render(kc_, T_world_camera_.inverse(), light, true, false);
    const auto predicted = project(kc_, T_world_camera_.inverse() * on_wall(T_world_projector_, kp_, square_centre));
    ASSERT_TRUE(predicted.has_value());
    ASSERT_TRUE(predicted->x() > 20 && predicted->y() > 20 && predicted->x() < kc_.width - 20 &&
                predicted->y() < kc_.height - 20)
        << "test geometry: square must land inside the camera image, predicted " << predicted->transpose();
    const auto seen = test::bright_centroid(out.colour_bgr, 2.0);
    ASSERT_TRUE(seen.has_value());
    EXPECT_NEAR(seen->x, predicted->x(), 1.0);
    EXPECT_NEAR(seen->y, predicted->y(), 1.0);
    // Sub-pixel in practice; keep the figure visible in the log.
    std::printf("square at projector (%.0f, %.0f): camera error (%.3f, %.3f) px\n", square_centre.x(),
                square_centre.y(), seen->x - predicted->x(), seen->y - predicted->y());
  }
}

TEST_F(ProjectiveTexture, LightingModelIsAlbedoTimesAmbientPlusProjector) {
  Lighting light;
  light.ambient = 0.2;
  light.projector_brightness = 0.6;
  light.exposure = 1.0;
  cv::Mat frame(kp_.height, kp_.width, CV_8UC3, cv::Scalar(0, 128, 255));  // BGR: red 255, green 128
  renderer_.set_projector_image(frame);
  const RenderOutput out = renderer_.render(kc_, T_world_camera_.inverse(), light, true, false);
  // A wall point inside the projector frustum, and one outside it (ambient only).
  const Eigen::Vector3d lit = on_wall(T_world_projector_, kp_, {960.0, 540.0});
  const auto uv = project(kc_, T_world_camera_.inverse() * lit);
  ASSERT_TRUE(uv.has_value());
  const cv::Vec3b px =
      out.colour_bgr.at<cv::Vec3b>(static_cast<int>(std::lround(uv->y())), static_cast<int>(std::lround(uv->x())));
  EXPECT_NEAR(px[2], 255.0 * 0.5 * (0.2 + 0.6 * 1.0), 1.5);
  EXPECT_NEAR(px[1], 255.0 * 0.5 * (0.2 + 0.6 * 128.0 / 255.0), 1.5);
  EXPECT_NEAR(px[0], 255.0 * 0.5 * 0.2, 1.5);
  const Eigen::Vector3d dark(-0.8, 0.0, 0.0);
  const auto in_projector = project(kp_, T_world_projector_.inverse() * dark);
  ASSERT_TRUE(in_projector.has_value());
  ASSERT_LT(in_projector->x(), -50.0) << "test geometry: point must be outside the projector frustum";
  const auto uv_dark = project(kc_, T_world_camera_.inverse() * dark);
  ASSERT_TRUE(uv_dark.has_value());
  ASSERT_TRUE(uv_dark->x() >= 0 && uv_dark->y() >= 0 && uv_dark->x() < kc_.width && uv_dark->y() < kc_.height)
      << "test geometry: point must be seen by the camera, at " << uv_dark->transpose() << " projector "
      << in_projector->transpose();
  const cv::Vec3b pd = out.colour_bgr.at<cv::Vec3b>(static_cast<int>(std::lround(uv_dark->y())),
                                                    static_cast<int>(std::lround(uv_dark->x())));
  EXPECT_NEAR(pd[2], 255.0 * 0.5 * 0.2, 1.5);
  // Exposure scales and the result clamps at white.
  light.exposure = 4.0;
  const RenderOutput bright = renderer_.render(kc_, T_world_camera_.inverse(), light, true, false);
  EXPECT_EQ(bright.colour_bgr.at<cv::Vec3b>(static_cast<int>(std::lround(uv->y())),
                                            static_cast<int>(std::lround(uv->x())))[2],
            255);
}

TEST_F(ProjectiveTexture, OccluderCastsShadowOnTheWall) {
  // A box between projector and wall; the camera sees the wall behind it from the side.
  const Eigen::Vector3d box_centre = T_world_projector_ * Eigen::Vector3d(0.0, 0.0, 0.5);
  renderer_.add_mesh(make_box("box", box_centre, T_world_projector_.linear(), {0.06, 0.06, 0.06}));
  renderer_.set_projector_image(cv::Mat(kp_.height, kp_.width, CV_8UC3, cv::Scalar::all(255)));
  const Eigen::Isometry3d T_world_camera = look_at({-0.6, 0.3, 1.0}, {0.1, 0.0, 0.0}, {0, 1, 0});
  Lighting light;
  light.ambient = 0.2;
  light.projector_brightness = 0.8;
  const RenderOutput out = renderer_.render(kc_, T_world_camera.inverse(), light, true, false);
  const auto uv_of = [&](const Eigen::Vector3d& p) {
    const auto uv = project(kc_, T_world_camera.inverse() * p);
    return cv::Point(static_cast<int>(std::lround(uv->x())), static_cast<int>(std::lround(uv->y())));
  };
  const Eigen::Vector2d box_pixel = *project(kp_, T_world_projector_.inverse() * box_centre);
  const Eigen::Vector3d shadowed = on_wall(T_world_projector_, kp_, box_pixel);
  const Eigen::Vector3d lit = on_wall(T_world_projector_, kp_, box_pixel + Eigen::Vector2d(400.0, 0.0));
  EXPECT_NEAR(out.colour_bgr.at<cv::Vec3b>(uv_of(shadowed))[1], 255.0 * 0.5 * 0.2, 1.5);
  EXPECT_NEAR(out.colour_bgr.at<cv::Vec3b>(uv_of(lit))[1], 255.0 * 0.5 * 1.0, 1.5);
}

}  // namespace
}  // namespace mpar::render
