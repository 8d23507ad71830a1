// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "mpar/projection_render/generator.hpp"
#include "test_support.hpp"

namespace mpar::projection_render {
namespace {

using test::eq1;

constexpr int kSquaresX = 8;
constexpr int kSquaresY = 6;
constexpr int kSquarePx = 64;
constexpr int kCells = 2;  // texture = board plus a white margin one square wide

// A checkerboard poster (black top-left square, white margin) on a 0.6 m x 0.48 m rectangle.
struct CheckerWall {
  Eigen::Vector3d centre{0.05, 0.12, 0.0};
  Eigen::Vector2d size_m{0.6, 0.48};
  render::Mesh mesh;
  std::vector<Eigen::Vector3d> inner_corners_world;

  CheckerWall() {
    cv::Mat texture((kSquaresY + kCells) * kSquarePx, (kSquaresX + kCells) * kSquarePx, CV_8UC3);
    for (int v = 0; v < texture.rows; ++v) {
      for (int u = 0; u < texture.cols; ++u) {
        const int i = u / kSquarePx - 1;
        const int j = v / kSquarePx - 1;
        const bool on_board = i >= 0 && j >= 0 && i < kSquaresX && j < kSquaresY;
        const bool black = on_board && (i + j) % 2 == 0;
        texture.at<cv::Vec3b>(v, u) = black ? cv::Vec3b(0, 0, 0) : cv::Vec3b(255, 255, 255);
      }
    }
    mesh = render::make_rectangle("checker", centre, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), size_m);
    mesh.texture_bgr = texture;
    mesh.decal_layer = 1;
    // Texel edge at texture x = (i + 1) * 64 px lies at centre + ((i + 1) / 10 - 0.5) * width * x_axis.
    const double nx = kSquaresX + kCells;
    const double ny = kSquaresY + kCells;
    for (int j = 1; j < kSquaresY; ++j) {
      for (int i = 1; i < kSquaresX; ++i) {
        inner_corners_world.push_back(
            centre + Eigen::Vector3d(((i + 1) / nx - 0.5) * size_m.x(), (0.5 - (j + 1) / ny) * size_m.y(), 0.0));
      }
    }
  }
};

std::vector<render::Mesh> model_with(const render::Mesh& poster) {
  std::vector<render::Mesh> model;
  model.push_back(render::make_rectangle("wall", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                         Eigen::Vector3d::UnitY(), Eigen::Vector2d(2.0, 1.5)));
  // A distinct flat colour: the textured mode must give the albedo itself (no lighting).
  model.back().albedo_rgb = Eigen::Vector3f(0.2F, 0.4F, 0.6F);
  model.push_back(poster);
  return model;
}

TEST(Textured, CheckerCornersLandWhereEq1PutsThemFromObliquePoses) {
  const CheckerWall board;
  const auto projector = test::rig_projector();
  RenderGeneratorSettings settings;  // textured is the default mode
  ProjectionRenderGenerator gen(settings, model_with(board.mesh), {}, projector);
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> poses = {
      // The projector throws upwards (only ~7 deg of its view is below the axis): aim at the board's foot.
      {{0.05, -0.1, 1.2}, {0.05, -0.15, 0.0}},   // head-on
      {{0.55, -0.05, 1.1}, {0.05, -0.15, 0.0}},  // ~25 deg from the right
      {{-0.75, 0.0, 0.9}, {0.05, -0.17, 0.0}},   // ~40 deg from the left
      {{0.2, -0.6, 1.2}, {0.05, -0.2, 0.0}},     // from below
  };
  double worst = 0.0;
  for (const auto& [eye, target] : poses) {
    const auto pose = test::pose_at(eye, target, 2.0);
    cv::Mat frame;
    const GeneratedFrame out = gen.generate(pose, 2.0, frame);
    ASSERT_TRUE(out.content_shown()) << out.outcome.to_string();
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> found;
    ASSERT_TRUE(cv::findChessboardCorners(grey, cv::Size(kSquaresX - 1, kSquaresY - 1), found,
                                          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        << "eye " << eye.transpose();
    cv::cornerSubPix(grey, found, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
    ASSERT_EQ(found.size(), board.inner_corners_world.size());
    for (const Eigen::Vector3d& x : board.inner_corners_world) {
      const Eigen::Vector2d expected = eq1(projector, pose.T_world_projector, x);
      double best = 1e9;
      for (const auto& f : found) best = std::min(best, (Eigen::Vector2d(f.x, f.y) - expected).norm());
      EXPECT_LE(best, 0.5) << "corner " << x.transpose() << " eye " << eye.transpose();
      worst = std::max(worst, best);
    }
  }
  RecordProperty("worst_corner_error_px", std::to_string(worst));
  EXPECT_LE(worst, 0.25);  // what it measures (≈ 0.1 px): keep the margin visible
}

TEST(Textured, ReducedRenderScaleKeepsFeaturesInPlace) {
  const CheckerWall board;
  const auto projector = test::rig_projector();
  const auto pose = test::pose_at({0.55, -0.05, 1.1}, {0.05, -0.15, 0.0}, 0.0);
  for (const bool lens : {false, true}) {
    RenderGeneratorSettings settings;
    settings.textured_render_scale = 0.5;
    settings.precompensate_distortion = lens;
    planar_pose::CameraInfo info;
    info.width_px = projector.width;
    info.height_px = projector.height;
    info.K = projector.K();
    info.D = {lens ? -0.06 : 0.0, 0.0, 0.0, 0.0, 0.0};
    info.P.leftCols<3>() = info.K;
    ProjectionRenderGenerator gen(settings, model_with(board.mesh), {}, info);
    cv::Mat frame;
    ASSERT_TRUE(gen.generate(pose, 0.0, frame).content_shown());
    ASSERT_EQ(frame.size(), cv::Size(1920, 1080));
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    std::vector<Eigen::Vector2d> ideal;
    for (const auto& x : board.inner_corners_world) ideal.push_back(eq1(projector, pose.T_world_projector, x));
    const auto expected = planar_pose::distort_pixels(info, ideal);
    std::vector<cv::Point2f> found;
    for (const auto& p : expected) found.emplace_back(static_cast<float>(p.x() - 1.5), static_cast<float>(p.y() + 1.5));
    cv::cornerSubPix(grey, found, cv::Size(6, 6), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
    for (std::size_t i = 0; i < found.size(); ++i) {
      EXPECT_LE((Eigen::Vector2d(found[i].x, found[i].y) - expected[i]).norm(), 0.5)
          << "lens " << lens << " corner " << i;
    }
  }
}

TEST(Textured, FrameIsTheAlbedoAndBlackOffTheModel) {
  const CheckerWall board;
  const auto projector = test::rig_projector();
  ProjectionRenderGenerator gen(RenderGeneratorSettings{}, model_with(board.mesh), {}, projector);
  // From the side so that part of the frame sees past the wall's edge.
  const auto pose = test::pose_at({1.4, -0.2, 0.9}, {0.6, -0.3, 0.0}, 0.0);
  cv::Mat frame;
  const GeneratedFrame out = gen.generate(pose, 0.0, frame);
  ASSERT_TRUE(out.content_shown()) << out.outcome.to_string();
  // A wall point away from the poster shows the wall albedo (0.2, 0.4, 0.6) exactly (BGR 153, 102, 51).
  const Eigen::Vector2d uv = eq1(projector, pose.T_world_projector, {0.7, -0.3, 0.0});
  const cv::Vec3b wall =
      frame.at<cv::Vec3b>(static_cast<int>(std::lround(uv.y())), static_cast<int>(std::lround(uv.x())));
  EXPECT_NEAR(wall[0], 153, 1);
  EXPECT_NEAR(wall[1], 102, 1);
  EXPECT_NEAR(wall[2], 51, 1);
  // Beyond the wall's right edge (x > 1) nothing is rendered: black.
  const Eigen::Vector2d beyond = eq1(projector, pose.T_world_projector, {1.1, -0.3, 0.0});
  ASSERT_GE(beyond.x(), 0.0);
  ASSERT_LT(beyond.x(), 1919.0);
  EXPECT_EQ(frame.at<cv::Vec3b>(static_cast<int>(std::lround(beyond.y())), static_cast<int>(std::lround(beyond.x()))),
            cv::Vec3b(0, 0, 0));
  // Content depth range from the rendered depth: the wall spans roughly 0.6 .. 2 m here.
  EXPECT_GT(out.stats.min_depth_m, 0.3);
  EXPECT_LT(out.stats.max_depth_m, 4.0);
  EXPECT_GT(out.stats.render_ms, 0.0);
}

// A projector lens with visible barrel distortion (≈ 30 px at the frame corners).
planar_pose::CameraInfo distorted_projector() {
  const auto k = test::rig_projector();
  planar_pose::CameraInfo info;
  info.camera_name = "projector";
  info.width_px = k.width;
  info.height_px = k.height;
  info.K << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0;
  info.distortion_model = "plumb_bob";
  info.D = {-0.06, 0.01, 0.0005, -0.0004, 0.0};
  info.P.leftCols<3>() = info.K;
  return info;
}

TEST(Textured, LensPrecompensationPutsCornersAtTheDistortedPixel) {
  const CheckerWall board;
  const planar_pose::CameraInfo lens = distorted_projector();
  const auto projector = pinhole_from_camera_info(lens, 0.1, 10.0);
  RenderGeneratorSettings settings;
  settings.precompensate_distortion = true;
  ProjectionRenderGenerator gen(settings, model_with(board.mesh), {}, lens);
  const auto pose = test::pose_at({0.55, -0.05, 1.1}, {0.05, -0.15, 0.0}, 0.0);
  cv::Mat frame;
  ASSERT_TRUE(gen.generate(pose, 0.0, frame).content_shown());
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  std::vector<Eigen::Vector2d> ideal;
  for (const auto& x : board.inner_corners_world) ideal.push_back(eq1(projector, pose.T_world_projector, x));
  const auto physical = planar_pose::distort_pixels(lens, ideal);
  std::vector<cv::Point2f> found;
  for (const auto& p : physical) found.emplace_back(static_cast<float>(p.x() + 1.5), static_cast<float>(p.y() - 1.5));
  cv::cornerSubPix(grey, found, cv::Size(6, 6), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  double worst = 0.0;
  double shift = 0.0;
  for (std::size_t i = 0; i < found.size(); ++i) {
    worst = std::max(worst, (Eigen::Vector2d(found[i].x, found[i].y) - physical[i]).norm());
    shift = std::max(shift, (physical[i] - ideal[i]).norm());
  }
  EXPECT_GT(shift, 5.0);  // the lens moves these corners visibly...
  EXPECT_LE(worst, 0.5);  // ...and the frame follows it
}

}  // namespace
}  // namespace mpar::projection_render
