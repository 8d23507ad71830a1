// SPDX-License-Identifier: Apache-2.0
// IcpSettings' parameter table: the README shows it, every setting is in it under the name the
// node declares, the stage lists are set one at a time, and a running tracker takes the live
// settings and refuses the others.
#include <gtest/gtest.h>

#include <mpar_test/error_message.hpp>
#include <set>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/icp_tracker/icp_tracker.hpp"

namespace mpar::icp {
namespace {

using mpar_test::invalid_argument_message;

void set(IcpSettings& s, const std::string& name, const params::Value& v) {
  const params::Field<IcpSettings>* f = params::find(icp_parameters(), name);
  ASSERT_NE(f, nullptr) << name;
  f->set(s, v);
}

TEST(IcpParameters, ReadmeTableIsTheTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "icp_tracker",
                                                        params::markdown_table(icp_parameters())));
}

TEST(IcpParameters, EveryTableRuleHoldsForTheDefaultsAndNamesAreUnique) {
  EXPECT_TRUE(params::violations(icp_parameters(), IcpSettings{}).empty());
  EXPECT_TRUE(params::violations(registration_parameters(), RegistrationSettings{}).empty());
  std::set<std::string> names;
  for (const auto& f : icp_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  // Both sets under their prefix (but the shared model thinning), plus 4 top-level ones.
  EXPECT_EQ(icp_parameters().size(), 2 * (registration_parameters().size() - 1) + 4);
  for (const char* name : {"initialisation.method", "tracking.neighbour_search", "tracking.stages.source_points",
                           "initialisation.max_step_rotation_deg", "tracking.seed", "target_voxel_leaf_m",
                           "constant_velocity_prediction", "max_prediction_gap_s", "reinitialise_in_same_frame"}) {
    EXPECT_EQ(names.count(name), 1u) << name;
  }
}

TEST(IcpParameters, EachFieldReachesItsMember) {
  IcpSettings s;
  set(s, "initialisation.method", std::string("gicp"));
  set(s, "tracking.neighbour_search", std::string("pcl_kdtree_flann"));
  set(s, "tracking.max_rmse_m", 0.02);
  set(s, "initialisation.seed", std::int64_t{7});
  set(s, "max_prediction_gap_s", 0.25);
  EXPECT_EQ(s.initialisation.method, IcpMethod::gicp);
  EXPECT_EQ(s.tracking.method, IcpMethod::point_to_plane);
  EXPECT_EQ(s.tracking.neighbour_search, NeighbourSearch::pcl_kdtree_flann);
  EXPECT_EQ(s.tracking.max_rmse_m, 0.02);
  EXPECT_EQ(s.initialisation.max_rmse_m, IcpSettings{}.initialisation.max_rmse_m);
  EXPECT_EQ(s.initialisation.seed, 7u);
  EXPECT_EQ(s.max_prediction_gap_s, 0.25);
  // One model cloud serves both sets: one parameter sets both.
  set(s, "target_voxel_leaf_m", 0.02);
  EXPECT_EQ(s.tracking.target_voxel_leaf_m, 0.02);
  EXPECT_EQ(s.initialisation.target_voxel_leaf_m, 0.02);
  EXPECT_NO_THROW(s.validate());
  s.initialisation.target_voxel_leaf_m = 0.005;  // set in code: would be ignored, so refused
  EXPECT_NE(invalid_argument_message([&] { s.validate(); }).find("initialisation.target_voxel_leaf_m = 0.005"),
            std::string::npos);
}

TEST(IcpParameters, StageListsSetInAnyOrderGiveTheSameStages) {
  const std::vector<double> d{0.1, 0.05};
  const std::vector<std::int64_t> p{500, 4000}, it{12, 1};
  IcpSettings a, b;  // initialisation has 3 stages by default: both shrink to 2
  set(a, "initialisation.stages.max_correspondence_distance_m", d);
  set(a, "initialisation.stages.source_points", p);
  set(a, "initialisation.stages.max_iterations", it);
  set(b, "initialisation.stages.max_iterations", it);
  set(b, "initialisation.stages.max_correspondence_distance_m", d);
  set(b, "initialisation.stages.source_points", p);
  for (const IcpSettings* s : {&a, &b}) {
    ASSERT_EQ(s->initialisation.stages.size(), 2u);
    EXPECT_EQ(s->initialisation.stages[0].max_correspondence_distance_m, 0.1);
    EXPECT_EQ(s->initialisation.stages[1].source_points, 4000);
    EXPECT_EQ(s->initialisation.stages[0].max_iterations, 12);
    EXPECT_TRUE(s->violations().empty());
  }
  // Growing: tracking has 2 stages; all three lists of 3 entries give 3 stages.
  set(a, "tracking.stages.source_points", std::vector<std::int64_t>{1000, 2000, 6000});
  set(a, "tracking.stages.max_iterations", std::vector<std::int64_t>{10, 5, 1});
  set(a, "tracking.stages.max_correspondence_distance_m", std::vector<double>{0.05, 0.04, 0.03});
  ASSERT_EQ(a.tracking.stages.size(), 3u);
  EXPECT_EQ(a.tracking.stages[2].max_correspondence_distance_m, 0.03);
  EXPECT_TRUE(a.violations().empty());
}

TEST(IcpParameters, StageListsOfDifferentLengthsAreRefused) {
  IcpSettings s;
  // Only one list lengthened (e.g. a parameter file that forgot the other two): not padded.
  set(s, "tracking.stages.max_correspondence_distance_m", std::vector<double>{0.05, 0.04, 0.03});
  const std::string msg = invalid_argument_message([&] { s.validate("params/x.yaml"); });
  EXPECT_NE(msg.find("tracking.stages.max_correspondence_distance_m, source_points, max_iterations have 3, 2 and 2 "
                     "entries: must have the same length"),
            std::string::npos)
      << msg;
  // ... nor cut: one list shortened.
  IcpSettings t;
  set(t, "tracking.stages.max_iterations", std::vector<std::int64_t>{10});
  EXPECT_EQ(params::find(icp_parameters(), "tracking.stages.max_iterations")->get(t),
            params::Value(std::vector<std::int64_t>{10}));
  EXPECT_NE(invalid_argument_message([&] { t.validate(); }).find("have 2, 2 and 1 entries"), std::string::npos);
  // No stage at all.
  IcpSettings u;
  set(u, "tracking.stages.max_correspondence_distance_m", std::vector<double>{});
  set(u, "tracking.stages.source_points", std::vector<std::int64_t>{});
  set(u, "tracking.stages.max_iterations", std::vector<std::int64_t>{});
  EXPECT_TRUE(u.tracking.stages.empty());
  EXPECT_NE(invalid_argument_message([&] { u.validate(); }).find("at least one stage"), std::string::npos);
}

TEST(IcpParameters, SettingsThatNeedANewTargetAreRefused) {
  const IcpSettings s;
  IcpTracker tracker(s);
  IcpSettings other = s;
  other.tracking.method = IcpMethod::gicp;
  other.initialisation.neighbour_search = NeighbourSearch::pcl_kdtree_flann;
  other.tracking.target_voxel_leaf_m = other.initialisation.target_voxel_leaf_m = 0.02;
  EXPECT_EQ(invalid_argument_message([&] { tracker.update_live_settings(other); }),
            "IcpTracker: target_voxel_leaf_m, initialisation.neighbour_search, tracking.method can only be set at "
            "construction");
  EXPECT_EQ(tracker.settings().tracking.method, IcpMethod::point_to_plane);
  // Invalid: refused, tracker unchanged.
  other = s;
  other.tracking.min_inlier_ratio = 2.0;
  EXPECT_THROW(tracker.update_live_settings(other), std::invalid_argument);
  EXPECT_EQ(tracker.settings().tracking.min_inlier_ratio, s.tracking.min_inlier_ratio);
  // Live: taken.
  other = s;
  other.tracking.min_inlier_ratio = 0.7;
  other.reinitialise_in_same_frame = true;
  tracker.update_live_settings(other);
  EXPECT_EQ(tracker.settings().tracking.min_inlier_ratio, 0.7);
  EXPECT_TRUE(tracker.settings().reinitialise_in_same_frame);
}

}  // namespace
}  // namespace mpar::icp
