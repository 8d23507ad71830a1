// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "mpar/projection_render/generator.hpp"
#include "test_support.hpp"

namespace mpar::projection_render {
namespace {

using test::centroid;
using test::eq1;

// Distance of p from segment a-b (pixels).
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

struct LinePatternScene : ::testing::Test {
  // On the wall, visible; on the wall behind the cube (hidden from the projector); on the cube's face.
  const Eigen::Vector3d on_wall{-0.3, 0.1, 0.0};
  const Eigen::Vector3d behind_box{0.3, 0.0, 0.0};
  const Eigen::Vector3d on_box{0.3, 0.02, 0.2};
  // Horizontal line on the wall at y = -0.05, passing behind the cube: seen from the projector at
  // x = 0, wall points with x in [0.2, 0.48] are hidden (side face, then front face).
  const Eigen::Vector3d line_a{-0.5, -0.05, 0.0};
  const Eigen::Vector3d line_b{0.7, -0.05, 0.0};
  RenderGeneratorSettings settings;
  LinePattern pattern;

  void SetUp() override {
    settings.mode = RenderMode::line_pattern;
    pattern.points_world_m = {on_wall, behind_box, on_box};
    pattern.polylines_world_m = {{line_a, line_b}};
  }
};

TEST_F(LinePatternScene, PointsLandWhereEq1PutsThemOccludedOnesAreCulledRestIsBlack) {
  const auto projector = test::rig_projector();
  ProjectionRenderGenerator gen(settings, test::wall_and_box(), pattern, projector);
  // Projector 1.2 m from the wall, optical centre at x = 0 (throws upwards: aim below the content).
  const auto pose = test::pose_at({0.0, -0.15, 1.2}, {0.0, -0.35, 0.0}, 1.0);
  cv::Mat frame;
  const GeneratedFrame out = gen.generate(pose, 1.01, frame);
  ASSERT_TRUE(out.content_shown()) << out.outcome.to_string();
  ASSERT_EQ(frame.size(), cv::Size(1920, 1080));
  ASSERT_EQ(frame.type(), CV_8UC3);

  EXPECT_EQ(out.stats.points_visible, 2);
  EXPECT_EQ(out.stats.points_occluded, 1);
  EXPECT_EQ(out.stats.points_outside, 0);
  EXPECT_EQ(out.stats.segments_visible, 1);
  EXPECT_GT(out.stats.samples_occluded, 10);
  EXPECT_GT(out.stats.samples_visible, 100);
  // Nearest shown content: the point on the cube face; farthest: the line's far end on the wall.
  const Eigen::Isometry3d T_projector_world = pose.T_world_projector.inverse();
  EXPECT_NEAR(out.stats.min_depth_m, (T_projector_world * on_box).z(), 1e-9);
  EXPECT_NEAR(out.stats.max_depth_m, (T_projector_world * line_b).z(), 1e-3);

  const Eigen::Isometry3d& T = pose.T_world_projector;
  // Red = points (BGR channel 2): centroid at the eq. 1 pixel.
  for (const Eigen::Vector3d& x : {on_wall, on_box}) {
    const Eigen::Vector2d expected = eq1(projector, T, x);
    double mass = 0.0;
    const Eigen::Vector2d c = centroid(frame, 2, expected, 12, &mass);
    EXPECT_GT(mass, 255.0 * 50) << x.transpose();
    EXPECT_LE((c - expected).norm(), 0.5)
        << "point " << x.transpose() << " at " << c.transpose() << ", eq. 1 " << expected.transpose();
    EXPECT_LE((c - expected).norm(), 0.1);  // what it measures: anti-aliased disc, 1/16 px centre
  }
  double hidden_mass = -1.0;
  centroid(frame, 2, eq1(projector, T, behind_box), 12, &hidden_mass);
  EXPECT_EQ(hidden_mass, 0.0) << "the point behind the cube must not be drawn";

  // Green = the line: lit where the wall is visible, dark behind the cube.
  for (double x = -0.45; x <= 0.65; x += 0.01) {
    const Eigen::Vector2d uv = eq1(projector, T, {x, line_a.y(), 0.0});
    double mass = 0.0;
    centroid(frame, 1, uv, 2, &mass);
    if (x < 0.18 || x > 0.50) {
      EXPECT_GT(mass, 255.0 * 5) << "visible line at x = " << x;
    } else if (x > 0.22 && x < 0.46) {
      EXPECT_EQ(mass, 0.0) << "line behind the cube at x = " << x;
    }
  }

  // Black everywhere else: every lit pixel is on a visible disc or the line's visible part
  // (anti-aliased edges reach up to ~1.7 px beyond the nominal radius and caps).
  const double radius = settings.point_radius_px + 2.0;
  const double half_width = 0.5 * settings.line_thickness_px + 2.0;
  const Eigen::Vector2d la = eq1(projector, T, line_a);
  const Eigen::Vector2d lb = eq1(projector, T, line_b);
  const std::vector<Eigen::Vector2d> discs = {eq1(projector, T, on_wall), eq1(projector, T, on_box)};
  int lit = 0;
  int stray = 0;
  for (int v = 0; v < frame.rows; ++v) {
    for (int u = 0; u < frame.cols; ++u) {
      const cv::Vec3b px = frame.at<cv::Vec3b>(v, u);
      if (px[0] == 0 && px[1] == 0 && px[2] == 0) continue;
      ++lit;
      const Eigen::Vector2d p(u, v);
      bool explained = px[0] == 0 && segment_distance(p, la, lb) <= half_width;
      for (const auto& d : discs) explained = explained || (px[0] == 0 && (p - d).norm() <= radius);
      stray += explained ? 0 : 1;
    }
  }
  EXPECT_GT(lit, 1000);
  EXPECT_EQ(stray, 0);
}

TEST_F(LinePatternScene, FullResolutionDepthMapAndLine8GiveTheSameCulling) {
  settings.depth_map_scale = 1.0;
  settings.anti_aliased = false;
  const auto projector = test::rig_projector();
  ProjectionRenderGenerator gen(settings, test::wall_and_box(), pattern, projector);
  const auto pose = test::pose_at({0.1, -0.1, 1.1}, {0.05, -0.3, 0.0}, 1.0);
  cv::Mat frame;
  const GeneratedFrame out = gen.generate(pose, 1.0, frame);
  ASSERT_TRUE(out.content_shown()) << out.outcome.to_string();
  EXPECT_EQ(gen.last_depth_map().size(), cv::Size(1920, 1080));
  EXPECT_EQ(out.stats.points_visible, 2);
  EXPECT_EQ(out.stats.points_occluded, 1);
  // The depth map is the model's projector z: the wall point straight ahead of the projector.
  const Eigen::Vector3d on_wall_p = pose.T_world_projector.inverse() * on_wall;
  const Eigen::Vector2d uv = eq1(projector, pose.T_world_projector, on_wall);
  EXPECT_NEAR(
      gen.last_depth_map().at<float>(static_cast<int>(std::lround(uv.y())), static_cast<int>(std::lround(uv.x()))),
      on_wall_p.z(), 2e-3);
  const Eigen::Vector2d c = centroid(frame, 2, uv, 12);
  EXPECT_LE((c - uv).norm(), 0.5);
}

TEST_F(LinePatternScene, SegmentsBehindTheProjectorOrOffFrameAreClippedNotWrapped) {
  LinePattern odd;
  // From the wall to a point behind the projector: only the part in front may be drawn.
  odd.polylines_world_m = {{{-0.3, 0.2, 0.0}, {0.4, 0.3, 2.5}},
                           // Far off to the side: entirely outside the frustum.
                           {{5.0, 0.0, 0.0}, {6.0, 0.0, 0.0}}};
  odd.points_world_m = {{0.0, 0.0, 3.0}, {4.0, 0.0, 0.0}};  // behind the projector; off frame
  ProjectionRenderGenerator gen(settings, test::wall_and_box(), odd, test::rig_projector());
  const auto pose = test::pose_at({0.0, -0.15, 1.2}, {0.0, -0.35, 0.0}, 1.0);
  cv::Mat frame;
  const GeneratedFrame out = gen.generate(pose, 1.0, frame);
  ASSERT_TRUE(out.content_shown()) << out.outcome.to_string();
  EXPECT_EQ(out.stats.points_outside, 2);
  EXPECT_EQ(out.stats.segments_outside, 1);
  EXPECT_EQ(out.stats.segments_visible, 1);
  // The drawn part starts at the wall end's eq. 1 pixel and stays on the projected line.
  const Eigen::Vector2d a = eq1(test::rig_projector(), pose.T_world_projector, {-0.3, 0.2, 0.0});
  double mass = 0.0;
  centroid(frame, 1, a, 3, &mass);
  EXPECT_GT(mass, 255.0 * 5);
  EXPECT_GE(out.stats.min_depth_m, 0.1 - 1e-9);  // clipped at the near plane, never behind
}

TEST_F(LinePatternScene, LensPrecompensationDrawsAtTheDistortedPixel) {
  const auto k = test::rig_projector();
  planar_pose::CameraInfo lens;
  lens.width_px = k.width;
  lens.height_px = k.height;
  lens.K << k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0;
  lens.D = {-0.06, 0.01, 0.0005, -0.0004, 0.0};
  lens.P.leftCols<3>() = lens.K;
  settings.precompensate_distortion = true;
  ProjectionRenderGenerator gen(settings, test::wall_and_box(), pattern, lens);
  const auto pose = test::pose_at({0.0, -0.15, 1.2}, {0.0, -0.35, 0.0}, 1.0);
  cv::Mat frame;
  const GeneratedFrame out = gen.generate(pose, 1.0, frame);
  ASSERT_TRUE(out.content_shown()) << out.outcome.to_string();
  EXPECT_EQ(out.stats.points_visible, 2);
  EXPECT_EQ(out.stats.points_occluded, 1);
  for (const Eigen::Vector3d& x : {on_wall, on_box}) {
    const Eigen::Vector2d ideal = eq1(k, pose.T_world_projector, x);
    const Eigen::Vector2d physical = planar_pose::distort_pixels(lens, {ideal}).front();
    ASSERT_GT((physical - ideal).norm(), 3.0);
    const Eigen::Vector2d c = centroid(frame, 2, physical, 12);
    EXPECT_LE((c - physical).norm(), 0.5) << x.transpose();
  }
  // The straight wall line bends with the lens: its far end sits at the distorted pixel.
  const Eigen::Vector2d end =
      planar_pose::distort_pixels(lens, {eq1(k, pose.T_world_projector, {0.65, -0.05, 0.0})}).front();
  double mass = 0.0;
  centroid(frame, 1, end, 2, &mass);
  EXPECT_GT(mass, 255.0 * 5);
}

TEST(GridPattern, LinesAndCrossingsOnThePlane) {
  const Eigen::Vector3d centre(0.6, 0.0, 0.5);
  const Eigen::Vector3d x_axis(-1.0, 0.0, 0.0);
  const Eigen::Vector3d y_axis(0.0, 0.0, 1.0);
  const LinePattern grid = make_grid_pattern(centre, x_axis, y_axis, {0.4, 0.3}, 0.1);
  ASSERT_EQ(grid.polylines_world_m.size(), 5U + 4U);
  ASSERT_EQ(grid.points_world_m.size(), 5U * 4U);
  EXPECT_EQ(grid.segment_count(), 9U);
  for (const auto& p : grid.points_world_m) {
    EXPECT_NEAR(p.y(), 0.0, 1e-12);  // on the plane y = 0
    EXPECT_LE(std::abs(p.x() - 0.6), 0.2 + 1e-12);
    EXPECT_LE(std::abs(p.z() - 0.5), 0.15 + 1e-12);
  }
  EXPECT_TRUE(grid.points_world_m.front().isApprox(Eigen::Vector3d(0.8, 0.0, 0.35), 1e-12));
  EXPECT_TRUE(grid.points_world_m.back().isApprox(Eigen::Vector3d(0.4, 0.0, 0.65), 1e-12));
  // First line: along y at x = -0.2, spanning the full height.
  EXPECT_TRUE(grid.polylines_world_m[0][0].isApprox(Eigen::Vector3d(0.8, 0.0, 0.35), 1e-12));
  EXPECT_TRUE(grid.polylines_world_m[0][1].isApprox(Eigen::Vector3d(0.8, 0.0, 0.65), 1e-12));
  // Spacing not dividing the size: the remainder is split evenly.
  const LinePattern uneven =
      make_grid_pattern(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {0.25, 0.1}, 0.1);
  ASSERT_EQ(uneven.polylines_world_m.size(), 3U + 2U);
  EXPECT_NEAR(uneven.polylines_world_m[0][0].x(), -0.1, 1e-12);
  EXPECT_NEAR(uneven.polylines_world_m[3][0].x(), -0.125, 1e-12);

  LinePattern both = grid;
  append(both, uneven);
  EXPECT_EQ(both.points_world_m.size(), grid.points_world_m.size() + uneven.points_world_m.size());
  EXPECT_EQ(both.polylines_world_m.size(), 14U);

  EXPECT_THROW(make_grid_pattern(centre, x_axis, x_axis, {0.4, 0.3}, 0.1), std::invalid_argument);
  EXPECT_THROW(make_grid_pattern(centre, 2.0 * x_axis, y_axis, {0.4, 0.3}, 0.1), std::invalid_argument);
  EXPECT_THROW(make_grid_pattern(centre, x_axis, y_axis, {0.4, -0.3}, 0.1), std::invalid_argument);
  EXPECT_THROW(make_grid_pattern(centre, x_axis, y_axis, {0.4, 0.3}, 0.0), std::invalid_argument);
  EXPECT_THROW(make_grid_pattern(centre, x_axis, y_axis, {10.0, 10.0}, 1e-4), std::invalid_argument);
  try {
    make_grid_pattern({NAN, 0, 0}, x_axis, y_axis, {0.4, 0.3}, -1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("centre_world_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("spacing_m"), std::string::npos) << e.what();
  }
}

TEST(GridPattern, PaperGridOnTheCornerIsDrawnOnAllThreePlanes) {
  // Three planes meeting in a corner; a grid on each (paper Fig. 9-like pattern).
  std::vector<render::Mesh> corner;
  corner.push_back(render::make_rectangle("floor", {0.75, 0.75, 0.0}, Eigen::Vector3d::UnitX(),
                                          Eigen::Vector3d::UnitY(), {1.5, 1.5}));
  corner.push_back(render::make_rectangle("wall_a", {0.75, 0.0, 0.6}, -Eigen::Vector3d::UnitX(),
                                          Eigen::Vector3d::UnitZ(), {1.5, 1.2}));
  corner.push_back(render::make_rectangle("wall_b", {0.0, 0.75, 0.6}, Eigen::Vector3d::UnitY(),
                                          Eigen::Vector3d::UnitZ(), {1.5, 1.2}));
  LinePattern grid =
      make_grid_pattern({0.4, 0.0, 0.5}, -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), {0.4, 0.4}, 0.1);
  append(grid, make_grid_pattern({0.0, 0.4, 0.5}, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), {0.4, 0.4}, 0.1));
  append(grid, make_grid_pattern({0.4, 0.4, 0.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {0.4, 0.4}, 0.1));
  RenderGeneratorSettings s;
  s.mode = RenderMode::line_pattern;
  const auto projector = test::rig_projector();
  ProjectionRenderGenerator gen(s, corner, grid, projector);
  projection_planar::PoseInput pose;
  pose.valid = true;
  pose.outcome = Outcome::success();
  pose.T_world_projector = render::look_at({1.6, 1.6, 0.9}, {0.5, 0.5, 0.0}, Eigen::Vector3d::UnitZ());
  cv::Mat frame;
  const GeneratedFrame out = gen.generate(pose, 0.0, frame);
  ASSERT_TRUE(out.content_shown()) << out.outcome.to_string();
  EXPECT_EQ(out.stats.points_visible, 75);
  EXPECT_EQ(out.stats.points_occluded, 0);
  EXPECT_EQ(out.stats.segments_visible, 30);
  EXPECT_EQ(out.stats.samples_occluded, 0);
  for (const Eigen::Vector3d& x : grid.points_world_m) {
    const Eigen::Vector2d uv = eq1(projector, pose.T_world_projector, x);
    // Lines cross at the points: take the red disc only (lines are pure green).
    const Eigen::Vector2d c = centroid(frame, 2, uv, 9);
    EXPECT_LE((c - uv).norm(), 0.5) << x.transpose();
  }
}

}  // namespace
}  // namespace mpar::projection_render
