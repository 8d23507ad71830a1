// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>
#include <mpar_test/error_message.hpp>

#include <cmath>
#include <limits>
#include <mpar/icp_tracker/icp_registration.hpp>
#include <mpar/icp_tracker/icp_settings.hpp>
#include <mpar/icp_tracker/icp_tracker.hpp>
#include <stdexcept>

namespace mpar::icp {
namespace {

using mpar_test::invalid_argument_message;

TEST(IcpSettings, DefaultsAreValid) {
  EXPECT_TRUE(IcpSettings{}.violations().empty());
  EXPECT_NO_THROW(IcpSettings{}.validate());
  EXPECT_TRUE(RegistrationSettings{}.violations("").empty());
}

TEST(IcpSettings, EveryViolationIsListedWithItsKey) {
  IcpSettings s;
  s.tracking.voxel_leaf_m = -0.01;
  s.tracking.stages = {{0.05, 1000, 0}, {0.1, 100, 1}};
  s.tracking.min_inlier_ratio = 1.5;
  s.tracking.huber_delta_m = std::numeric_limits<double>::quiet_NaN();
  s.initialisation.stages = {};
  s.initialisation.max_step_rotation_deg = 270.0;
  s.initialisation.min_source_points = 3;
  s.max_prediction_gap_s = 0.0;
  const auto v = s.violations();
  EXPECT_EQ(v.size(), 10u);
  const std::string msg = invalid_argument_message([&] { s.validate("params/icp.yaml"); });
  // Each names the parameter as the node declares it.
  for (const char* key :
       {"params/icp.yaml", "tracking.voxel_leaf_m = -0.01", "tracking.stages.max_iterations = [0, 1]",
        "tracking.stages.max_correspondence_distance_m = [0.05, 0.1]: must not increase",
        "tracking.stages.source_points = [1000, 100]: each must be 0 (all) or >= min_source_points",
        "tracking.min_inlier_ratio", "tracking.huber_delta_m",
        "initialisation.stages.max_correspondence_distance_m = []", "initialisation.max_step_rotation_deg",
        "initialisation.min_source_points", "max_prediction_gap_s"})
    EXPECT_NE(msg.find(key), std::string::npos) << key << " missing in:\n" << msg;
}

TEST(IcpSettings, ConstructorsRejectInvalidSettings) {
  RegistrationSettings r;
  r.stages[0].source_points = 10;  // below min_source_points
  r.max_rmse_m = 0.0;
  const std::string msg = invalid_argument_message([&] { IcpRegistration reg(r); });
  EXPECT_NE(msg.find("stages.source_points"), std::string::npos) << msg;
  EXPECT_NE(msg.find("max_rmse_m"), std::string::npos) << msg;
  IcpSettings s;
  s.tracking.convergence_rotation_deg = -1.0;
  const std::string msg2 = invalid_argument_message([&] { IcpTracker tracker(s); });
  EXPECT_NE(msg2.find("tracking.convergence_rotation_deg"), std::string::npos) << msg2;
}

TEST(IcpRegistration, SetTargetRejectsBadModels) {
  IcpRegistration reg{RegistrationSettings{}};
  const std::vector<Eigen::Vector3f> pts{{0, 0, 0}, {1, 0, 0}};
  const std::vector<Eigen::Vector3f> nrm{{0, 0, 1}, {0, 0, 1}};
  EXPECT_NE(invalid_argument_message([&] { reg.set_target({}, {}); }).find("empty"), std::string::npos);
  EXPECT_NE(invalid_argument_message([&] { reg.set_target(pts, {nrm[0]}); }).find("2 points but 1 normals"),
            std::string::npos);
  auto nan_pts = pts;
  nan_pts[1].x() = std::nanf("");
  EXPECT_NE(invalid_argument_message([&] { reg.set_target(nan_pts, nrm); }).find("target point 1 is not finite"),
            std::string::npos);
  auto bad_n = nrm;
  bad_n[0] = {0, 0, 2};
  EXPECT_NE(invalid_argument_message([&] { reg.set_target(pts, bad_n); }).find("target normal 0"), std::string::npos);
  EXPECT_FALSE(reg.has_target());
}

TEST(IcpRegistration, AlignWithoutTargetReportsInsteadOfThrowing) {
  IcpRegistration reg{RegistrationSettings{}};
  const IcpResult r = reg.align({{0, 0, 1}}, Eigen::Isometry3d::Identity());
  EXPECT_EQ(r.outcome.code, Code::not_initialised) << r.outcome.to_string();
}

TEST(SourcePreparation, VoxelGridAveragesAndSkipsInvalidPoints) {
  // 1000 points in one 2 cm voxel + 1000 in another + NaN and too-close points.
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 1000; ++i) {
    const float f = static_cast<float>(i) / 1000.0F * 0.018F;
    pts.emplace_back(0.001F + f, 0.005F, 1.005F);
    pts.emplace_back(0.101F, 0.001F + f, 1.005F);
  }
  pts.emplace_back(std::nanf(""), 0.0F, 1.0F);
  pts.emplace_back(0.0F, 0.0F, 0.05F);
  const auto out = prepare_source(pts, 0.02, 0, 0.1, 1);
  ASSERT_EQ(out.size(), 2u);
  for (const auto& c : out) {
    const bool first = std::abs(c.x() - 0.0100F) < 1e-4F && std::abs(c.y() - 0.005F) < 1e-5F;
    const bool second = std::abs(c.x() - 0.101F) < 1e-5F && std::abs(c.y() - 0.0100F) < 1e-4F;
    EXPECT_TRUE(first || second) << c.transpose();
  }
  // No grid: only filtering; subset: at most max_points, deterministic for the seed.
  EXPECT_EQ(prepare_source(pts, 0.0, 0, 0.1, 1).size(), 2000u);
  // Stride thinning to at most 1001 input points: every 2nd point.
  EXPECT_EQ(prepare_source(pts, 0.0, 0, 0.1, 1, 1001).size(), 1000u);
  const auto a = prepare_source(pts, 0.0, 300, 0.1, 5);
  const auto b = prepare_source(pts, 0.0, 300, 0.1, 5);
  ASSERT_EQ(a.size(), 300u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
}

}  // namespace
}  // namespace mpar::icp
