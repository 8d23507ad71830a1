// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "mpar/projection_render/generator.hpp"
#include "test_support.hpp"

namespace mpar::projection_render {
namespace {

LinePattern one_grid() {
  return make_grid_pattern({-0.3, 0.0, 0.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {0.3, 0.2}, 0.1);
}

int lit(const cv::Mat& frame) { return cv::countNonZero(frame.reshape(1)); }

class FailSafe : public ::testing::TestWithParam<RenderMode> {};

TEST_P(FailSafe, StaleLostMissingAndImplausiblePosesGiveAnAllZeroFrame) {
  RenderGeneratorSettings settings;
  settings.mode = GetParam();
  ProjectionRenderGenerator gen(settings, test::wall_and_box(), one_grid(), test::rig_projector());
  const Eigen::Vector3d eye(0.0, -0.15, 1.2);
  const Eigen::Vector3d target(0.0, -0.35, 0.0);
  cv::Mat frame;

  GeneratedFrame out = gen.generate(test::pose_at(eye, target, 10.0), 10.05, frame);
  ASSERT_EQ(out.outcome.code, Code::ok) << out.outcome.to_string();
  EXPECT_GT(lit(frame), 1000);

  out = gen.generate(test::pose_at(eye, target, 10.0), 10.0 + settings.fail_safe.max_pose_age_s + 0.01, frame);
  EXPECT_EQ(out.outcome.code, Code::stale) << out.outcome.to_string();
  EXPECT_EQ(frame.size(), cv::Size(1920, 1080));
  EXPECT_EQ(frame.type(), CV_8UC3);
  EXPECT_EQ(lit(frame), 0);

  out = gen.generate(test::pose_at(eye, target, 11.0), 11.0, frame);  // recovers on a fresh pose
  EXPECT_EQ(out.outcome.code, Code::ok) << out.outcome.to_string();
  EXPECT_GT(lit(frame), 1000);

  auto lost = test::pose_at(eye, target, 12.0);
  lost.outcome = Outcome::failure(Code::diverged, "ICP diverged");
  out = gen.generate(lost, 12.0, frame);
  EXPECT_EQ(out.outcome.code, Code::diverged) << out.outcome.to_string();  // the tracker's code
  EXPECT_EQ(lit(frame), 0);

  out = gen.generate(projection_planar::PoseInput{}, 12.0, frame);
  EXPECT_EQ(out.outcome.code, Code::not_initialised) << out.outcome.to_string();
  EXPECT_EQ(lit(frame), 0);

  auto nan = test::pose_at(eye, target, 12.0);
  nan.T_world_projector.translation().y() = std::nan("");
  out = gen.generate(nan, 12.0, frame);
  EXPECT_EQ(out.outcome.code, Code::invalid_input) << out.outcome.to_string();
  EXPECT_EQ(lit(frame), 0);

  // 0.15 m in front of the wall: content nearer than min_content_depth_m (0.2 m) is implausible.
  out = gen.generate(test::pose_at({-0.3, -0.05, 0.15}, {-0.3, -0.1, 0.0}, 12.0), 12.0, frame);
  EXPECT_EQ(out.outcome.code, Code::quality_gate) << out.outcome.to_string();
  EXPECT_LT(out.stats.min_depth_m, settings.fail_safe.min_content_depth_m);
  EXPECT_EQ(lit(frame), 0);
}

INSTANTIATE_TEST_SUITE_P(BothModes, FailSafe, ::testing::Values(RenderMode::textured, RenderMode::line_pattern),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(FailSafe, MarkerFallbackIsRedOnly) {
  RenderGeneratorSettings settings;
  settings.fail_safe.fallback = "marker";
  ProjectionRenderGenerator gen(settings, test::wall_and_box(), {}, test::rig_projector());
  cv::Mat frame;
  const GeneratedFrame out = gen.generate(test::pose_at({0, 0, 1}, {0, -0.2, 0}, 0.0), 5.0, frame);
  EXPECT_EQ(out.outcome.code, Code::stale) << out.outcome.to_string();
  std::vector<cv::Mat> ch;
  cv::split(frame, ch);
  EXPECT_EQ(cv::countNonZero(ch[0]), 0);
  EXPECT_EQ(cv::countNonZero(ch[1]), 0);
  EXPECT_GT(cv::countNonZero(ch[2]), 10000);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

TEST(BadInput, ConstructorRejectsEveryProblemWithItsKey) {
  const auto model = test::wall_and_box();
  const auto projector = test::rig_projector();
  RenderGeneratorSettings line;
  line.mode = RenderMode::line_pattern;

  std::string e = error_of([&] { ProjectionRenderGenerator(RenderGeneratorSettings{}, {}, {}, projector); });
  EXPECT_NE(e.find("model: no meshes"), std::string::npos) << e;

  auto bad_model = model;
  bad_model[1].positions_m[3].y() = std::nanf("");
  e = error_of([&] { ProjectionRenderGenerator(RenderGeneratorSettings{}, bad_model, {}, projector); });
  EXPECT_NE(e.find("model[1] 'box': non-finite vertex"), std::string::npos) << e;

  auto zero = projector;
  zero.width = 0;
  zero.fx = 0.0;
  e = error_of([&] { ProjectionRenderGenerator(RenderGeneratorSettings{}, model, {}, zero); });
  EXPECT_NE(e.find("projector.width"), std::string::npos) << e;
  EXPECT_NE(e.find("projector.fx"), std::string::npos) << e;

  e = error_of([&] { ProjectionRenderGenerator(line, model, {}, projector); });
  EXPECT_NE(e.find("line_pattern mode needs at least one point or polyline"), std::string::npos) << e;

  LinePattern bad_pattern;
  bad_pattern.points_world_m = {{0, 0, 0}, {0, NAN, 0}};
  bad_pattern.polylines_world_m = {{{0, 0, 0}}, {{0, 0, 0}, {INFINITY, 0, 0}}};
  e = error_of([&] { ProjectionRenderGenerator(line, model, bad_pattern, projector); });
  EXPECT_NE(e.find("pattern.points_world_m[1]: must be finite"), std::string::npos) << e;
  EXPECT_NE(e.find("pattern.polylines_world_m[0]: needs at least 2 points"), std::string::npos) << e;
  EXPECT_NE(e.find("pattern.polylines_world_m[1][1]: must be finite"), std::string::npos) << e;
}

TEST(BadInput, SettingsListEveryViolation) {
  RenderGeneratorSettings s;
  s.line_thickness_px = 0;
  s.point_radius_px = NAN;
  s.line_colour_bgr = cv::Scalar(0, 300, 0);
  s.occlusion_tolerance_m = -0.1;
  s.sample_step_px = 0.0;
  s.depth_map_scale = 2.0;
  s.textured_render_scale = 0.1;
  s.depth_check_stride_px = 0;
  s.renderer.max_anisotropy = 0;
  s.fail_safe.max_pose_age_s = 0.0;
  s.fail_safe.fallback = "blink";
  EXPECT_EQ(s.violations().size(), 11U);
  const std::string e = error_of([&] { s.validate("render_generator.yaml"); });
  for (const char* key : {"render_generator.yaml", "line_thickness_px = 0", "point_radius_px = nan", "line_colour_bgr",
                          "occlusion_tolerance_m = -0.1", "sample_step_px = 0.0", "depth_map_scale = 2.0",
                          "textured_render_scale = 0.1", "depth_check_stride_px = 0", "renderer.max_anisotropy = 0",
                          "fail_safe.max_pose_age_s = 0.0", "fail_safe.fallback = \"blink\""}) {
    EXPECT_NE(e.find(key), std::string::npos) << key << " in " << e;
  }
  EXPECT_NO_THROW(RenderGeneratorSettings{}.validate());
  EXPECT_THROW(ProjectionRenderGenerator(s, test::wall_and_box(), {}, test::rig_projector()), std::invalid_argument);

  EXPECT_EQ(parse_render_mode("line_pattern"), RenderMode::line_pattern);
  EXPECT_EQ(parse_render_mode("textured"), RenderMode::textured);
  const std::string m = error_of([] { parse_render_mode("mesh", "projection.mode"); });
  EXPECT_NE(m.find("projection.mode: 'mesh'"), std::string::npos) << m;
}

}  // namespace
}  // namespace mpar::projection_render
