// SPDX-License-Identifier: Apache-2.0
// The evaluator node's parameter tables: the README shows them, the defaults keep their rules,
// a live change reaches the run's schedule and a restart-only one is refused.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <mpar/projection_evaluator/evaluator.hpp>
#include <mpar/projection_evaluator/photon_evaluator.hpp>
#include <mpar/projection_evaluator/run_settings.hpp>
#include <mpar/testing/readme_parameters.hpp>

using namespace mpar;
using namespace mpar::projection_evaluator;

namespace {

// Every parameter the node declares, in its order: the run, the evaluator, the buckets, the
// photon-time scoring.
std::vector<params::Row> node_rows() {
  std::vector<params::Row> rows;
  for (const auto& f : run_parameters()) rows.push_back({f, f.get(RunSettings{})});
  for (const auto& f : evaluator_parameters()) rows.push_back({f, f.get(EvaluatorSettings{})});
  for (const auto& f : bucket_parameters()) {
    params::Row row{f, f.get(BucketSettings{})};
    row.rule.name = "bucket_" + f.name;
    rows.push_back(row);
  }
  for (const auto& f : photon_parameters()) {
    params::Row row{f, f.get(PhotonSettings{})};
    row.rule.name = "photon_" + f.name;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(EvaluatorParameters, ReadmeTableIsTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projection_evaluator",
                                                        params::markdown_table(node_rows())));
}

TEST(EvaluatorParameters, EveryRuleHoldsForTheDefaultsAndEachNameIsDeclaredOnce) {
  EXPECT_NO_THROW(RunSettings{}.validate());
  EXPECT_NO_THROW(EvaluatorSettings{}.validate());
  EXPECT_NO_THROW(BucketSettings{}.validate());
  EXPECT_NO_THROW(PhotonSettings{}.validate());
  std::set<std::string> names;
  for (const auto& row : node_rows()) EXPECT_TRUE(names.insert(row.rule.name).second) << row.rule.name;
  // The names the shipped files and the bringups use.
  for (const char* n : {"scene_file", "bim_file", "tracking_topics", "frames", "png_every_n", "bucket_target_m",
                        "bucket_normal", "bucket_up", "csv_file", "output_dir", "status_period_s"}) {
    EXPECT_EQ(names.count(n), 1u) << n;
  }
}

TEST(EvaluatorParameters, CrossFieldRulesAreListedTogether) {
  EvaluatorSettings s;
  s.methods = {"pose/tracking", "pose/tracking"};
  s.truth_frames.world_frame.clear();
  s.buckets.normal_world = s.buckets.up_world;
  s.max_buffered_frames = 0;
  try {
    s.validate("node '/x'");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* key : {"node '/x'", "tracking_topics", "world_frame", "bucket_normal", "max_buffered_frames"}) {
      EXPECT_NE(what.find(key), std::string::npos) << key << " in " << what;
    }
  }
  BucketSettings b;
  b.target_world_m.x() = NAN;
  b.angle_width_deg = 0.0;
  EXPECT_EQ(b.violations("bucket_").size(), 2u);
}

TEST(EvaluatorParameters, LiveSnapshotIntervalAndStatusPeriodTakeEffectOnTheNextCall) {
  RunSettings s;
  s.png_every_n = 60;
  s.status_period_s = 1.0;
  RunSchedule schedule(s);
  EXPECT_TRUE(schedule.snapshot_due(0));
  EXPECT_FALSE(schedule.snapshot_due(30));
  EXPECT_TRUE(schedule.status_due(0));
  EXPECT_FALSE(schedule.status_due(500'000'000));  // 0.5 s after the last line
  s.png_every_n = 30;
  s.status_period_s = 0.25;
  schedule.update_live_settings(s);
  EXPECT_TRUE(schedule.snapshot_due(30));
  EXPECT_FALSE(schedule.snapshot_due(45));
  EXPECT_TRUE(schedule.status_due(500'000'000));
  EXPECT_FALSE(schedule.status_due(600'000'000));
  s.status_period_s = 0.0;  // no status lines from now on
  schedule.update_live_settings(s);
  EXPECT_FALSE(schedule.status_due(10'000'000'000));
}

TEST(EvaluatorParameters, RestartOnlySettingsAndBrokenRulesAreRefused) {
  RunSettings s;
  s.frames = 100;
  RunSchedule schedule(s);
  RunSettings other = s;
  other.frames = 5;
  other.csv_file = "/tmp/x.csv";
  try {
    schedule.update_live_settings(other);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "projection evaluator: frames, csv_file can only be set at start");
  }
  EXPECT_FALSE(schedule.done(5));
  EXPECT_TRUE(schedule.done(100));
  other = s;
  other.png_every_n = -1;  // below the rule: refused, schedule unchanged
  EXPECT_THROW(schedule.update_live_settings(other), std::invalid_argument);
  EXPECT_EQ(schedule.settings().png_every_n, 60);
}
