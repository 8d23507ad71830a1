// SPDX-License-Identifier: Apache-2.0
// The planar_pose parameter tables (node and PoseSettings): the README shows them, the defaults
// keep every rule, a live gate changes a running estimator's verdict from the next frame, and a
// change of the method (restart only) or an invalid value is refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <set>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/planar_pose/node_settings.hpp"
#include "mpar/planar_pose/pose_estimator.hpp"
#include "synthetic_view.hpp"

namespace mpar::planar_pose {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

std::string readme_table() {
  std::vector<params::Row> rows;
  for (const auto& f : planar_pose_node_parameters()) rows.push_back({f, f.get(PlanarPoseNodeSettings{})});
  for (const auto& f : pose_parameters()) rows.push_back({f, f.get(PoseSettings{})});
  return params::markdown_table(rows);
}

TEST(PoseParameters, ReadmeTableIsTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "planar_pose", readme_table()));
}

TEST(PoseParameters, DefaultsKeepEveryRuleAndEachNameIsDeclaredOnce) {
  EXPECT_NO_THROW(PoseSettings{}.validate());
  EXPECT_NO_THROW(PlanarPoseNodeSettings{}.validate());
  std::set<std::string> names;
  for (const auto& f : planar_pose_node_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  for (const auto& f : pose_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  // Every PoseSettings member has a row (13 members).
  EXPECT_EQ(pose_parameters().size(), 13u);
}

TEST(PoseParameters, ValidateListsTableAndCrossFieldViolations) {
  PoseSettings s;
  s.max_rms_px = 0.0;      // table: > 0
  s.min_tags = 3;          // cross-field: min_tags_ok (2) < min_tags
  s.outlier_factor = 0.5;  // cross-field: 0 or >= 1
  s.method = "dlt";        // table: one of
  try {
    s.validate("test");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* key : {"max_rms_px = 0.0", "min_tags_ok = 2", "outlier_factor = 0.5", "method = \"dlt\""}) {
      EXPECT_NE(what.find(key), std::string::npos) << key << " missing in: " << what;
    }
  }
}

TEST(PoseParameters, LiveWarnThresholdChangesTheVerdictFromTheNextFrame) {
  const TagMap map = load_tag_map(kParams + "/tag_map_wall.yaml");
  const CameraInfo camera = testing::test_camera();
  PoseEstimator estimator(map, camera, std::nullopt, PoseSettings{});
  std::mt19937 rng(11);
  const Eigen::Isometry3d truth = testing::look_at_wall(1.2, 0.0, 0.0);
  // Frames 1 s apart: the jump check does not apply.
  PoseResult r = estimator.estimate(testing::observe(map, camera, truth, 0.3, rng), 1.0);
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  std::printf("RMS at 0.3 px corner noise: %.3f px\n", r.rms_px);
  // Measured 0.418 px: well above the strict threshold below, well below the default 1 px.
  EXPECT_GT(r.rms_px, 0.1);
  EXPECT_LT(r.rms_px, 1.0);
  PoseSettings strict = estimator.settings();
  strict.warn_rms_px = 0.1;
  estimator.update_live_settings(strict);
  r = estimator.estimate(testing::observe(map, camera, truth, 0.3, rng), 2.0);
  EXPECT_EQ(r.outcome.code, Code::degraded) << r.outcome.to_string();
  EXPECT_GT(r.rms_px, 0.1);
  estimator.update_live_settings(PoseSettings{});
  r = estimator.estimate(testing::observe(map, camera, truth, 0.3, rng), 3.0);
  EXPECT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
}

TEST(PoseParameters, MethodChangeAndInvalidSettingsAreRefusedAndLeaveTheEstimator) {
  const TagMap map = load_tag_map(kParams + "/tag_map_wall.yaml");
  PoseEstimator estimator(map, testing::test_camera(), std::nullopt, PoseSettings{});
  PoseSettings other;
  other.method = "homography";
  other.warn_rms_px = 2.0;
  EXPECT_THROW(estimator.update_live_settings(other), std::invalid_argument);
  EXPECT_EQ(estimator.settings().method, "refined");
  EXPECT_EQ(estimator.settings().warn_rms_px, 1.0);
  EXPECT_EQ(estimator.method(), PoseMethod::refined);
  other = PoseSettings{};
  other.warn_rms_px = 5.0;  // above max_rms_px 3
  EXPECT_THROW(estimator.update_live_settings(other), std::invalid_argument);
  EXPECT_EQ(estimator.settings().warn_rms_px, 1.0);
}

}  // namespace
}  // namespace mpar::planar_pose
