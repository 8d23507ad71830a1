// SPDX-License-Identifier: Apache-2.0
// Distance and angle buckets, with samples exactly on bucket boundaries.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <mpar/projection_evaluator/buckets.hpp>
#include <mpar/renderer/camera_model.hpp>

#include "test_scenes.hpp"

using namespace mpar;
using namespace mpar::projection_evaluator;

namespace {

// A projector `distance_m` from the origin at `angle_deg` to the right of the wall's normal
// (+z), at height `height_m`, looking at the origin (planar experiment: up = world y).
Eigen::Isometry3d on_arc(double distance_m, double angle_deg, double height_m = 0.0) {
  const double a = angle_deg * M_PI / 180.0;
  const Eigen::Vector3d eye(distance_m * std::sin(a), height_m, distance_m * std::cos(a));
  return render::look_at(eye, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
}

}  // namespace

TEST(Buckets, CentreRoundsHalfWayAwayFromZero) {
  EXPECT_EQ(bucket_centre(95.0, 10.0), 100.0);
  EXPECT_EQ(bucket_centre(94.999, 10.0), 90.0);
  EXPECT_EQ(bucket_centre(104.999, 10.0), 100.0);
  EXPECT_EQ(bucket_centre(105.0, 10.0), 110.0);
  EXPECT_EQ(bucket_centre(2.5, 5.0), 5.0);
  EXPECT_EQ(bucket_centre(-2.5, 5.0), -5.0);
  EXPECT_EQ(bucket_centre(2.499, 5.0), 0.0);
  EXPECT_EQ(bucket_centre(-37.5, 5.0), -40.0);
}

TEST(Buckets, DistanceExactlyOnABoundary) {
  const ViewBucketing b{BucketSettings{}};
  // |t| is exactly 0.95 m and 1.05 m (sqrt of a square is exact): the half-way points go up.
  EXPECT_EQ(b.bucket_of(test::frontal(0.95)).distance_label, "100cm");
  EXPECT_EQ(b.bucket_of(test::frontal(1.05)).distance_label, "110cm");
  EXPECT_EQ(b.bucket_of(test::frontal(0.9499)).distance_label, "90cm");
  EXPECT_EQ(b.bucket_of(test::frontal(1.0499)).distance_label, "100cm");
  EXPECT_EQ(b.bucket_of(test::frontal(1.2)).distance_cm, 120.0);
}

TEST(Buckets, AngleAboutUpSignedTowardsTheRight) {
  const ViewBucketing b{BucketSettings{}};
  EXPECT_EQ(b.bucket_of(test::frontal(1.2)).angle_label, "+0deg");
  EXPECT_EQ(b.bucket_of(on_arc(1.2, 20.0)).angle_label, "+20deg");
  EXPECT_EQ(b.bucket_of(on_arc(1.2, -40.0)).angle_label, "-40deg");
  EXPECT_EQ(b.bucket_of(on_arc(1.2, 2.49)).angle_label, "+0deg");
  EXPECT_EQ(b.bucket_of(on_arc(1.2, 2.51)).angle_label, "+5deg");
  EXPECT_EQ(b.bucket_of(on_arc(1.2, -2.51)).angle_label, "-5deg");
  // Just left of the normal rounds to zero and is labelled +0, never -0.
  const ViewBucket left = b.bucket_of(on_arc(1.2, -1.0));
  EXPECT_EQ(left.angle_label, "+0deg");
  EXPECT_FALSE(std::signbit(left.angle_deg));
  // Height does not change the angle about up (it changes the distance).
  const ViewBucket high = b.bucket_of(on_arc(1.0, 30.0, 0.5));
  EXPECT_EQ(high.angle_label, "+30deg");
  EXPECT_EQ(high.distance_label, "110cm");  // sqrt(1 + 0.25) = 1.118 m
}

TEST(Buckets, CornerSweepAboutVerticalUp) {
  // The corner experiment's geometry: target on the corner's bisector, up = world z; only the
  // normal's horizontal part counts.
  BucketSettings s;
  s.target_world_m = Eigen::Vector3d(0.45, 0.45, 0.25);
  s.normal_world = Eigen::Vector3d(0.615457455, 0.615457455, 0.492365964);
  s.up_world = Eigen::Vector3d(0.0, 0.0, 2.0);
  const ViewBucketing b(s);
  const Eigen::Vector3d n_h = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  const Eigen::Vector3d right = Eigen::Vector3d::UnitZ().cross(n_h);
  for (double deg : {-30.0, 0.0, 30.0}) {
    const double a = deg * M_PI / 180.0;
    const Eigen::Vector3d eye =
        s.target_world_m + 1.0 * (std::cos(a) * n_h + std::sin(a) * right) + 0.3 * Eigen::Vector3d::UnitZ();
    const ViewBucket v = b.bucket_of(render::look_at(eye, s.target_world_m, Eigen::Vector3d::UnitZ()));
    EXPECT_EQ(v.angle_deg, deg);
    EXPECT_EQ(v.distance_label, "100cm");  // sqrt(1 + 0.09) = 1.044 m
  }
}

TEST(Buckets, BadGeometryIsRefusedWithTheRule) {
  auto refused = [](const BucketSettings& s) {
    try {
      ViewBucketing b(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string head = "bucket settings: invalid settings:\n  ";
  BucketSettings parallel;
  parallel.normal_world = Eigen::Vector3d(0.0, 3.0, 0.0);  // along up
  EXPECT_EQ(refused(parallel),
            head + "normal = [0.0, 3.0, 0.0], up = [0.0, 1.0, 0.0]: must be non-zero, finite and not parallel");
  BucketSettings zero_normal;
  zero_normal.normal_world = Eigen::Vector3d::Zero();
  EXPECT_EQ(refused(zero_normal),
            head + "normal = [0.0, 0.0, 0.0], up = [0.0, 1.0, 0.0]: must be non-zero, finite and not parallel");
  BucketSettings zero_up;
  zero_up.up_world = Eigen::Vector3d::Zero();
  EXPECT_EQ(refused(zero_up),
            head + "normal = [0.0, 0.0, 1.0], up = [0.0, 0.0, 0.0]: must be non-zero, finite and not parallel");
  BucketSettings inf_up;
  inf_up.up_world = Eigen::Vector3d(INFINITY, 1.0, 0.0);
  EXPECT_EQ(refused(inf_up),
            head + "normal = [0.0, 0.0, 1.0], up = [inf, 1.0, 0.0]: must be non-zero, finite and not parallel");
  BucketSettings nan_up;
  nan_up.up_world = Eigen::Vector3d(NAN, 1.0, 0.0);
  EXPECT_EQ(refused(nan_up), head + "up = [nan, 1.0, 0.0]: must be a number, not NaN");
  BucketSettings no_width;
  no_width.angle_width_deg = 0.0;
  EXPECT_EQ(refused(no_width), head + "angle_width_deg = 0.0: must be > 0 deg");
  BucketSettings inf_width;
  inf_width.distance_width_cm = INFINITY;
  EXPECT_EQ(refused(inf_width), head + "distance_width_cm = inf: must be finite");
  EXPECT_EQ(refused(BucketSettings{}), "accepted");
}
