// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <random>

#include "mpar/planar_pose/homography.hpp"

namespace mpar::planar_pose {
namespace {

Eigen::Vector2d apply(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  return (h * p.homogeneous()).hnormalized();
}

}  // namespace

TEST(Homography, DltRecoversExactHomography) {
  Eigen::Matrix3d truth;
  truth << 900, 30, 640, -20, 950, 360, 0.05, -0.08, 1.0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector2d> src, dst;
  for (int i = 0; i < 20; ++i) {
    src.emplace_back(u(rng), u(rng));
    dst.push_back(apply(truth, src.back()));
  }
  const auto h = estimate_homography_dlt(src, dst);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->norm(), 1.0, 1e-12);
  for (std::size_t i = 0; i < src.size(); ++i) EXPECT_LT((apply(*h, src[i]) - dst[i]).norm(), 1e-8);
  // Four points are the minimum.
  const auto h4 = estimate_homography_dlt({src.begin(), src.begin() + 4}, {dst.begin(), dst.begin() + 4});
  ASSERT_TRUE(h4);
  EXPECT_LT((apply(*h4, src[10]) - dst[10]).norm(), 1e-6);
}

TEST(Homography, DegenerateInputsGiveNullopt) {
  const std::vector<Eigen::Vector2d> three{{0, 0}, {1, 0}, {0, 1}};
  EXPECT_FALSE(estimate_homography_dlt(three, three));
  const std::vector<Eigen::Vector2d> line{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}};
  EXPECT_FALSE(estimate_homography_dlt(line, line));
  std::vector<Eigen::Vector2d> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_FALSE(estimate_homography_dlt(square, three));
  std::vector<Eigen::Vector2d> with_nan = square;
  with_nan[2].x() = std::nan("");
  EXPECT_FALSE(estimate_homography_dlt(with_nan, square));
  const std::vector<Eigen::Vector2d> same(4, Eigen::Vector2d(1, 1));
  EXPECT_FALSE(estimate_homography_dlt(same, square));
}

TEST(Homography, DecompositionRecoversPose) {
  Eigen::Matrix3d k;
  k << 1000, 0, 639.5, 0, 1000, 359.5, 0, 0, 1;
  Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
  T_camera_board.linear() = (Eigen::AngleAxisd(2.8, Eigen::Vector3d(0.1, 1, 0.2).normalized())).toRotationMatrix();
  T_camera_board.translation() = Eigen::Vector3d(0.1, -0.05, 1.3);
  Eigen::Matrix3d rt;
  rt.col(0) = T_camera_board.linear().col(0);
  rt.col(1) = T_camera_board.linear().col(1);
  rt.col(2) = T_camera_board.translation();
  // Any scale and sign of H must give the same pose.
  for (double s : {1.0, -3.7, 1e-3}) {
    const auto T = decompose_homography(s * k * rt, k, Eigen::Vector2d(0, 0));
    ASSERT_TRUE(T);
    EXPECT_LT((T->matrix() - T_camera_board.matrix()).norm(), 1e-9) << s;
  }
}

}  // namespace mpar::planar_pose
