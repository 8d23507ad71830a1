// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <stdexcept>

#include "mpar/apriltag_detector/tag_image.hpp"

namespace mpar::apriltag {

TEST(TagImage, Tag36h11LayoutHasQuietRingAndBlackBorder) {
  const TagLayout layout = tag_layout("tag36h11");
  EXPECT_EQ(layout.total_width_cells, 10);
  EXPECT_EQ(layout.width_at_border_cells, 8);
  EXPECT_EQ(layout.border_start_cells, 1);
  EXPECT_EQ(layout.code_count, 587);
  const cv::Mat cells = tag_cells("tag36h11", 0);
  ASSERT_EQ(cells.rows, 10);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(cells.at<uint8_t>(0, i), 255);
    EXPECT_EQ(cells.at<uint8_t>(9, i), 255);
  }
  for (int i = 1; i < 9; ++i) {
    EXPECT_EQ(cells.at<uint8_t>(1, i), 0);
    EXPECT_EQ(cells.at<uint8_t>(8, i), 0);
    EXPECT_EQ(cells.at<uint8_t>(i, 1), 0);
    EXPECT_EQ(cells.at<uint8_t>(i, 8), 0);
  }
}

TEST(TagImage, DifferentIdsGiveDifferentImages) {
  const cv::Mat a = tag_cells("tag36h11", 0);
  const cv::Mat b = tag_cells("tag36h11", 1);
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1), 0.0);
}

TEST(TagImage, BadFamilyOrIdThrows) {
  EXPECT_THROW(tag_cells("tag99h99", 0), std::invalid_argument);
  EXPECT_THROW(tag_cells("tag36h11", 587), std::invalid_argument);
  EXPECT_THROW(tag_cells("tag36h11", -1), std::invalid_argument);
}

}  // namespace mpar::apriltag
