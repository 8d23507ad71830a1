// SPDX-License-Identifier: Apache-2.0
// The projection_planar node's parameter tables (generator node, fail-safe, content, warp): the
// README shows them, the defaults keep every rule, a live fail-safe change takes effect on the
// next frame and an invalid one is refused and leaves the old settings.
#include <gtest/gtest.h>

#include <set>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/projection_planar/generator.hpp"
#include "mpar/projection_planar/node_settings.hpp"
#include "mpar/projection_planar/photon_timing.hpp"
#include "pose_fixture.hpp"

namespace mpar::projection_planar {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

template <class S>
void add_rows(std::vector<params::Row>& rows, const params::Table<S>& table) {
  for (const auto& f : table) rows.push_back({f, f.get(S{})});
}

std::vector<params::Row> all_rows() {
  std::vector<params::Row> rows;
  add_rows(rows, planar_node_parameters());
  add_rows(rows, generator_node_parameters());
  add_rows(rows, fail_safe_parameters());
  add_rows(rows, warp_parameters());
  return rows;
}

TEST(ProjectionPlanarParameters, ReadmeTableIsTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_planar",
                                                        params::markdown_table(all_rows())));
}

TEST(ProjectionPlanarParameters, ReadmePredictionTableIsTheTable) {
  std::vector<params::Row> rows;
  add_rows(rows, photon_timing_parameters());
  EXPECT_TRUE(
      mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "photon_timing", params::markdown_table(rows)));
  EXPECT_NO_THROW(PhotonTimingSettings{}.validate());
}

TEST(ProjectionPlanarParameters, DefaultsKeepEveryRuleAndEachNameIsDeclaredOnce) {
  EXPECT_NO_THROW(FailSafeSettings{}.validate());
  EXPECT_NO_THROW(GeneratorNodeSettings{}.validate());
  EXPECT_NO_THROW(PlanarNodeSettings{}.validate());
  EXPECT_NO_THROW(WarpSettings{}.validate());
  std::set<std::string> names;
  for (const auto& r : all_rows()) EXPECT_TRUE(names.insert(r.rule.name).second) << r.rule.name;
}

TEST(ProjectionPlanarParameters, CrossFieldRuleOfTheDepthLimits) {
  FailSafeSettings s;
  s.min_content_depth_m = 3.0;
  s.max_content_depth_m = 2.0;  // each within its range, but not above the minimum
  const auto v = s.violations();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].rfind("max_content_depth_m = 2.0", 0), 0u) << v[0];
}

TEST(ProjectionPlanarParameters, LivePoseAgeTakesEffectOnTheNextFrameAndInvalidIsRefused) {
  PlanarProjectionGenerator gen(load_content(kParams + "/content_planar.yaml"),
                                planar_pose::load_camera_info(kParams + "/calibration/projector.yaml"), WarpSettings{},
                                FailSafeSettings{});
  cv::Mat frame;
  // 0.2 s old: stale with the default 0.15 s.
  EXPECT_EQ(gen.generate(test::pose_facing_wall(10.0), 10.2, frame).outcome.code, Code::stale);
  FailSafeSettings relaxed;
  relaxed.max_pose_age_s = 0.3;
  gen.update_fail_safe(relaxed);
  EXPECT_EQ(gen.generate(test::pose_facing_wall(10.0), 10.2, frame).outcome.code, Code::ok);
  EXPECT_GT(cv::countNonZero(frame.reshape(1)), 10000);

  FailSafeSettings bad = relaxed;
  bad.max_pose_age_s = -1.0;
  EXPECT_THROW(gen.update_fail_safe(bad), std::invalid_argument);
  EXPECT_EQ(gen.policy().settings().max_pose_age_s, 0.3);
  EXPECT_EQ(gen.generate(test::pose_facing_wall(10.0), 10.2, frame).outcome.code, Code::ok);
}

}  // namespace
}  // namespace mpar::projection_planar
