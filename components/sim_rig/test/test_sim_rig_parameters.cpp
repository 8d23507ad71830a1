// SPDX-License-Identifier: Apache-2.0
// The sim_rig tables (the node's parameters, the rig file's trajectory block): the README shows
// them, the defaults keep their rules, broken rules are all listed, poses survive the table's
// number form, and a rate change keeps sim time continuous.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <mpar/sim_rig/node_settings.hpp>
#include <mpar/sim_rig/rig.hpp>
#include <mpar/testing/readme_parameters.hpp>

#include "test_support.hpp"

namespace mpar::sim_rig {
namespace {

bool starts_one_of(const std::vector<std::string>& v, const std::string& head) {
  for (const auto& m : v) {
    if (m.rfind(head, 0) == 0) return true;
  }
  return false;
}

TEST(SimRigParameters, ReadmeTablesAreTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "sim_rig",
                                                        params::markdown_table(sim_rig_node_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "sim_rig_trajectory",
                                                        params::markdown_table(trajectory_parameters())));
}

TEST(SimRigParameters, DefaultsKeepEveryRuleAndNamesAreUnique) {
  EXPECT_NO_THROW(SimRigNodeSettings{}.validate());
  // The default fixed trajectory has no pose: a rig file must give one; the other blocks are valid.
  TrajectorySettings t;
  EXPECT_TRUE(params::violations(trajectory_parameters(), t).empty());
  t.type = TrajectoryType::sweep;
  EXPECT_NO_THROW(t.validate());
  t.type = TrajectoryType::random;
  EXPECT_NO_THROW(t.validate());
  for (const auto* names : {&sim_rig_node_parameters()}) {
    std::set<std::string> seen;
    for (const auto& f : *names) EXPECT_TRUE(seen.insert(f.name).second) << f.name;
  }
  std::set<std::string> seen;
  for (const auto& f : trajectory_parameters()) {
    EXPECT_TRUE(seen.insert(f.name).second) << f.name;
    EXPECT_EQ(f.change, params::Change::at_start) << f.name;
  }
}

TEST(SimRigParameters, NodeSettingsListEveryBrokenRule) {
  SimRigNodeSettings s;
  s.rate_hz = 0.0;
  s.max_steps = -1;
  s.occlusion_intervals_s = {2.0, 1.0, 3.0};
  try {
    s.validate("node '/sim'");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("node '/sim'", 0), 0u) << what;
    for (const char* head :
         {"\n  rate_hz = 0.0:", "\n  max_steps = -1:", "\n  occlusion_intervals_s = [2.0, 1.0, 3.0]: must hold",
          "\n  occlusion_intervals_s = [2.0, 1.0, 3.0]: interval 0"}) {
      EXPECT_NE(what.find(head), std::string::npos) << head << " in " << what;
    }
  }
  // An exposure longer than the frame period, and the time model's ranges.
  s = SimRigNodeSettings{};
  s.rate_hz = 50.0;
  s.camera_exposure_s = 0.025;
  s.exposure_samples = 0;
  s.projector_refresh_hz = 0.5;
  s.display_lag_s = -0.001;
  s.shown_samples = 0;
  try {
    s.validate("node '/sim'");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* head :
         {"\n  camera_exposure_s = 0.025: must be at most one frame period", "\n  exposure_samples = 0:",
          "\n  projector_refresh_hz = 0.5:", "\n  display_lag_s = -0.001:", "\n  shown_samples = 0:"}) {
      EXPECT_NE(what.find(head), std::string::npos) << head << " in " << what;
    }
  }
  s.camera_exposure_s = 0.02;  // exactly one period at 50 Hz is allowed
  s.exposure_samples = 4;
  s.projector_refresh_hz = 120.0;
  s.display_lag_s = 0.0;
  s.shown_samples = 5;
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.camera_timing().exposure_samples, 4);
  EXPECT_DOUBLE_EQ(s.projector_timing().refresh_hz, 120.0);
  s = SimRigNodeSettings{};
  s.occlusion_intervals_s = {1.0, 2.0, 5.0, 6.5};
  EXPECT_NO_THROW(s.validate());
  EXPECT_FALSE(s.occluded(0.99));
  EXPECT_TRUE(s.occluded(1.0));
  EXPECT_FALSE(s.occluded(2.0));
  EXPECT_TRUE(s.occluded(6.0));
}

TEST(SimRigParameters, TrajectoryViolationsCoverTableAndCrossFieldRules) {
  TrajectorySettings t;
  t.type = TrajectoryType::sweep;
  t.sweep.distances_m = {1.0, -0.5};
  t.sweep.angles_deg = {};
  t.sweep.up = Eigen::Vector3d(0.0, 2.0, 0.0);
  t.random.components = 0;  // not the selected block: the table's rule still holds for it
  const auto v = t.violations("trajectory.");
  EXPECT_TRUE(starts_one_of(v, "trajectory.sweep.distances_m = [1.0, -0.5]: must be > 0")) << v.size();
  EXPECT_TRUE(starts_one_of(v, "trajectory.sweep.angles_deg: needs at least one angle"));
  EXPECT_TRUE(starts_one_of(v, "trajectory.sweep.up: must be a unit vector"));
  EXPECT_TRUE(starts_one_of(v, "trajectory.random.components = 0:"));
  EXPECT_EQ(v.size(), 4u);
  TrajectorySettings r;
  r.type = TrajectoryType::random;
  r.random.period_min_s = 5.0;
  r.random.period_max_s = 4.0;
  EXPECT_EQ(r.violations(""), std::vector<std::string>{"random.period_max_s: must be >= period_min_s"});
}

TEST(SimRigParameters, PosesSurviveTheTablesNumberForm) {
  const RigDescription rig = load_rig(test::params_file("sim_rig.yaml"));
  const auto& poses = *params::find(trajectory_parameters(), "fixed.poses");
  const params::Value numbers = poses.get(rig.trajectory);
  ASSERT_EQ(std::get<std::vector<double>>(numbers).size(), 6u * rig.trajectory.fixed.T_world_anchor.size());
  TrajectorySettings back;
  poses.set(back, numbers);
  ASSERT_EQ(back.fixed.T_world_anchor.size(), rig.trajectory.fixed.T_world_anchor.size());
  for (std::size_t i = 0; i < back.fixed.T_world_anchor.size(); ++i) {
    EXPECT_TRUE(back.fixed.T_world_anchor[i].isApprox(rig.trajectory.fixed.T_world_anchor[i], 1e-12)) << i;
  }
  EXPECT_THROW(poses.set(back, params::Value(std::vector<double>{1.0, 2.0})), std::invalid_argument);
  const auto& up = *params::find(trajectory_parameters(), "sweep.up");
  EXPECT_THROW(up.set(back, params::Value(std::vector<double>{0.0, 1.0})), std::invalid_argument);
}

TEST(SimRigParameters, SimTimeStaysContinuousAcrossARateChange) {
  // Without a change step k is exactly k / rate (the lock-step stamps of recorded bags).
  EXPECT_EQ(step_time_s(7, 0, 0.0, 30.0), 7.0 / 30.0);
  // From 10 Hz to 20 Hz after step 4 (t = 0.4 s): step 5 comes 0.05 s later.
  EXPECT_DOUBLE_EQ(step_time_s(5, 4, 0.4, 20.0), 0.45);
  EXPECT_DOUBLE_EQ(step_time_s(8, 4, 0.4, 20.0), 0.6);
}

}  // namespace
}  // namespace mpar::sim_rig
