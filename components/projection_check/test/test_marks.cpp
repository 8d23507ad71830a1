// SPDX-License-Identifier: Apache-2.0
// The planned grid of dots and the projector image that shows them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "check_scene.hpp"
#include "mpar/projection_check/marks.hpp"

namespace mpar::projection_check {
namespace {

TEST(Marks, GridSpansTheContentRectangle) {
  MarkSettings s;
  s.rows = 3;
  s.cols = 4;
  s.origin_x_m = -0.1;
  s.origin_y_m = 0.2;
  s.width_m = 0.9;
  s.height_m = 0.5;
  const MarkLayout layout(s);
  ASSERT_EQ(layout.marks().size(), 12u);
  EXPECT_NEAR(layout.marks()[0].surface_m.x(), -0.1, 1e-12);
  EXPECT_NEAR(layout.marks()[0].surface_m.y(), 0.2, 1e-12);
  EXPECT_NEAR(layout.marks()[11].surface_m.x(), 0.8, 1e-12);
  EXPECT_NEAR(layout.marks()[11].surface_m.y(), 0.7, 1e-12);
  EXPECT_EQ(layout.marks()[5].row, 1);
  EXPECT_EQ(layout.marks()[5].col, 1);
  EXPECT_NEAR(layout.marks()[5].surface_m.x(), 0.2, 1e-12);
}

// Each dot's intensity centroid in the projector image is the homography's image of its centre:
// the supersampled disc is the perspective image of the planned disc.
TEST(Marks, RenderedDotsSitWhereTheHomographyPutsThem) {
  const test::Rig rig = test::make_rig(1.0, 20.0);
  const MarkLayout layout{MarkSettings{}};
  const Eigen::Matrix3d H = rig.H_projector_surface();
  const MarkImage image = render_marks(layout, H, rig.projector_size);
  ASSERT_EQ(image.image.type(), CV_8UC1);
  ASSERT_EQ(image.marks.size(), layout.marks().size());
  double max_error_px = 0.0;
  for (std::size_t i = 0; i < layout.marks().size(); ++i) {
    ASSERT_TRUE(image.marks[i].outcome.ok()) << image.marks[i].outcome.to_string();
    const Eigen::Vector2d expected = (H * layout.marks()[i].surface_m.homogeneous()).hnormalized();
    EXPECT_LT((image.marks[i].projector_px - expected).norm(), 1e-9);
    // Centroid in a 40 px box (a dot is ~18 px across at 1 m).
    double sw = 0, sx = 0, sy = 0;
    const int cx = static_cast<int>(std::lround(expected.x())), cy = static_cast<int>(std::lround(expected.y()));
    for (int y = cy - 20; y <= cy + 20; ++y) {
      for (int x = cx - 20; x <= cx + 20; ++x) {
        const double w = image.image.at<std::uint8_t>(y, x);
        sw += w;
        sx += w * x;
        sy += w * y;
      }
    }
    ASSERT_GT(sw, 0.0);
    max_error_px = std::max(max_error_px, (Eigen::Vector2d(sx / sw, sy / sw) - expected).norm());
  }
  std::printf("[ figures  ] rendered dot centroid vs H * centre: max %.4f projector px\n", max_error_px);
  EXPECT_LT(max_error_px, 0.05);  // measured 0.0xx
}

TEST(Marks, DotsTheProjectorCannotReachAreReportedAndNotDrawn) {
  const test::Rig rig = test::make_rig(1.0, 0.0);
  MarkSettings s;
  s.origin_x_m = -0.7;  // the left column is 1 m left of the content centre, beyond the projector's image
  s.width_m = 1.0;
  s.cols = 3;
  const MarkLayout layout(s);
  const MarkImage image = render_marks(layout, rig.H_projector_surface(), rig.projector_size);
  int unreachable = 0;
  for (std::size_t i = 0; i < layout.marks().size(); ++i) {
    if (layout.marks()[i].col == 0) {
      EXPECT_EQ(image.marks[i].outcome.code, Code::insufficient_data);
      ++unreachable;
    } else {
      EXPECT_TRUE(image.marks[i].outcome.ok()) << i << ": " << image.marks[i].outcome.to_string();
    }
  }
  EXPECT_EQ(unreachable, s.rows);
  EXPECT_THROW(render_marks(layout, Eigen::Matrix3d::Zero(), rig.projector_size), std::invalid_argument);
  EXPECT_THROW(render_marks(layout, rig.H_projector_surface(), cv::Size(0, 10)), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::projection_check
