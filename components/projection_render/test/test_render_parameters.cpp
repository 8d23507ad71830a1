// SPDX-License-Identifier: Apache-2.0
// The projection_render node's parameter tables (generator node, fail-safe, model file, render
// settings, renderer): the README shows them, the defaults keep every rule, a live line-pattern
// setting changes the next frame, and a change of a construction-time setting is refused.
#include <gtest/gtest.h>

#include <set>

#include <mpar/projection_planar/node_settings.hpp>
#include <mpar/testing/readme_parameters.hpp>

#include "mpar/projection_render/generator.hpp"
#include "test_support.hpp"

namespace mpar::projection_render {
namespace {

template <class S>
void add_rows(std::vector<params::Row>& rows, const params::Table<S>& table, const std::string& prefix = "") {
  for (const auto& f : table) {
    params::Row row{f, f.get(S{})};
    row.rule.name = prefix + row.rule.name;
    rows.push_back(row);
  }
}

std::vector<params::Row> all_rows() {
  std::vector<params::Row> rows;
  add_rows(rows, render_node_parameters());
  add_rows(rows, projection_planar::generator_node_parameters());
  add_rows(rows, projection_planar::fail_safe_parameters());
  add_rows(rows, render_parameters());
  add_rows(rows, render::renderer_parameters(), "renderer.");
  return rows;
}

TEST(RenderParameters, ReadmeTableIsTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_render",
                                                        params::markdown_table(all_rows())));
}

TEST(RenderParameters, DefaultsKeepEveryRuleAndEachNameIsDeclaredOnce) {
  EXPECT_TRUE(RenderGeneratorSettings{}.violations().empty());
  EXPECT_NO_THROW(RenderNodeSettings{}.validate());
  std::set<std::string> names;
  for (const auto& r : all_rows()) EXPECT_TRUE(names.insert(r.rule.name).second) << r.rule.name;
}

TEST(RenderParameters, ColourMustHaveThreeChannels) {
  RenderGeneratorSettings s;
  const auto* f = params::find(render_parameters(), "line_colour_bgr");
  ASSERT_NE(f, nullptr);
  EXPECT_THROW(f->set(s, params::Value(std::vector<double>{0.0, 255.0})), std::invalid_argument);
  f->set(s, params::Value(std::vector<double>{10.0, 20.0, 30.0}));
  EXPECT_EQ(s.line_colour_bgr, cv::Scalar(10.0, 20.0, 30.0));
}

int lit(const cv::Mat& frame) { return cv::countNonZero(frame.reshape(1)); }

TEST(RenderParameters, LiveLineThicknessChangesTheNextFrameAndConstructionSettingsAreRefused) {
  RenderGeneratorSettings settings;
  settings.mode = RenderMode::line_pattern;
  settings.point_radius_px = 0.0;  // lines only: the lit area is the lines' width times their length
  const LinePattern pattern =
      make_grid_pattern({-0.3, 0.0, 0.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {0.3, 0.2}, 0.1);
  ProjectionRenderGenerator gen(settings, test::wall_and_box(), pattern, test::rig_projector());
  const auto pose = test::pose_at({0.0, -0.15, 1.2}, {0.0, -0.35, 0.0}, 1.0);
  cv::Mat frame;
  ASSERT_EQ(gen.generate(pose, 1.0, frame).outcome.code, Code::ok);
  const int thin = lit(frame);
  ASSERT_GT(thin, 1000);

  RenderGeneratorSettings thick = settings;
  thick.line_thickness_px = 9;  // 3 times the default 3 px
  gen.update_live_settings(thick);
  ASSERT_EQ(gen.generate(pose, 1.0, frame).outcome.code, Code::ok);
  const int wide = lit(frame);
  std::printf("lit channel values: 3 px lines %d, 9 px lines %d (ratio %.2f)\n", thin, wide,
              static_cast<double>(wide) / thin);
  // Three times the nominal width, but anti-aliased lines light about width + 2 px and crossings
  // overlap: measured ratio 1.83. Above 1.5 the change took effect; never above the width ratio.
  EXPECT_GT(wide, 3 * thin / 2);
  EXPECT_LT(wide, 3 * thin);

  RenderGeneratorSettings other = thick;
  other.mode = RenderMode::textured;
  other.depth_map_scale = 1.0;
  try {
    gen.update_live_settings(other);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mode, depth_map_scale: can only be set at construction"), std::string::npos) << what;
  }
  other = thick;
  other.line_thickness_px = 0;  // out of its rule
  EXPECT_THROW(gen.update_live_settings(other), std::invalid_argument);
  EXPECT_EQ(gen.settings().mode, RenderMode::line_pattern);
  EXPECT_EQ(gen.settings().line_thickness_px, 9);
}

TEST(RenderParameters, LiveFailSafeChangeTakesEffect) {
  ProjectionRenderGenerator gen(RenderGeneratorSettings{}, test::wall_and_box(), {}, test::rig_projector());
  const auto pose = test::pose_at({0.0, -0.15, 1.2}, {0.0, -0.35, 0.0}, 1.0);
  cv::Mat frame;
  EXPECT_EQ(gen.generate(pose, 1.2, frame).outcome.code, Code::stale);  // 0.2 s > 0.15 s
  RenderGeneratorSettings relaxed;
  relaxed.fail_safe.max_pose_age_s = 0.3;
  gen.update_live_settings(relaxed);
  EXPECT_EQ(gen.generate(pose, 1.2, frame).outcome.code, Code::ok);
}

}  // namespace
}  // namespace mpar::projection_render
