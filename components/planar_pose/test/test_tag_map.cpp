// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <stdexcept>

#include "mpar/planar_pose/tag_map.hpp"

namespace mpar::planar_pose {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

std::string expect_error(const std::string& yaml, const std::string& needle) {
  try {
    parse_tag_map(yaml, "map.yaml");
    ADD_FAILURE() << "expected an error containing '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("map.yaml"), std::string::npos) << e.what();
    return e.what();
  }
  return {};
}

const std::string kHead = "tag_map:\n  name: t\n  tags:\n";

}  // namespace

TEST(TagMap, WallPosterLayout) {
  const TagMap map = load_tag_map(kParams + "/tag_map_wall.yaml");
  EXPECT_EQ(map.name, "wall_poster");
  EXPECT_EQ(map.family, "tag36h11");
  EXPECT_EQ(map.frame_id, "world");
  ASSERT_EQ(map.tags.size(), 14u);
  EXPECT_TRUE(map.T_world_board.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  for (int id = 0; id < 14; ++id) {
    const int i = map.index_of(id);
    ASSERT_GE(i, 0);
    const auto& tag = map.tags[static_cast<std::size_t>(i)];
    EXPECT_DOUBLE_EQ(tag.size_m, 0.10);
    const double cx = (id % 7 - 3) * 0.15, cy = id < 7 ? 0.075 : -0.075;
    EXPECT_NEAR((tag.corners_world_m[0] - Eigen::Vector3d(cx - 0.05, cy - 0.05, 0)).norm(), 0, 1e-12) << id;
    EXPECT_NEAR((tag.corners_world_m[1] - Eigen::Vector3d(cx + 0.05, cy - 0.05, 0)).norm(), 0, 1e-12) << id;
    EXPECT_NEAR((tag.corners_world_m[2] - Eigen::Vector3d(cx + 0.05, cy + 0.05, 0)).norm(), 0, 1e-12) << id;
    EXPECT_NEAR((tag.corners_world_m[3] - Eigen::Vector3d(cx - 0.05, cy + 0.05, 0)).norm(), 0, 1e-12) << id;
    EXPECT_NEAR((map.corners_board_m[static_cast<std::size_t>(i)][2] - Eigen::Vector2d(cx + 0.05, cy + 0.05)).norm(), 0,
                1e-12);
  }
  EXPECT_EQ(map.index_of(14), -1);
}

TEST(TagMap, DuplicateIdsAreAnError) {
  expect_error(kHead +
                   "    - {id: 3, size_m: 0.1, position_m: [0, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n"
                   "    - {id: 3, size_m: 0.1, position_m: [0.2, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n",
               "duplicate id 3 (also tags[0])");
}

TEST(TagMap, NonPlanarBoardIsAnError) {
  expect_error(kHead +
                   "    - {id: 0, size_m: 0.1, position_m: [0, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n"
                   "    - {id: 1, size_m: 0.1, position_m: [0.2, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n"
                   "    - {id: 2, size_m: 0.1, position_m: [0.4, 0, 0.01], orientation_xyzw: [0, 0, 0, 1]}\n",
               "off the board plane (non-planar board");
  // A tag turned 90 degrees about y is not on the board either.
  expect_error(
      kHead +
          "    - {id: 0, size_m: 0.1, position_m: [0, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n"
          "    - {id: 1, size_m: 0.1, position_m: [0.2, 0, 0], orientation_xyzw: [0, 0.7071068, 0, 0.7071068]}\n",
      "face normal differs");
}

TEST(TagMap, BadSizesAndDegenerateCornersAreErrors) {
  const std::string msg =
      expect_error(kHead +
                       "    - {id: 0, size_m: 0.0, position_m: [0, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n"
                       "    - {id: 1, size_m: -0.1, position_m: [0.2, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n"
                       "    - {id: -2, size_m: 0.1, position_m: [0.4, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n",
                   "tags[0] (id 0).size_m: must be finite and > 0");
  EXPECT_NE(msg.find("tags[1] (id 1).size_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tags[2] (id -2).id: must be >= 0"), std::string::npos) << msg;
  expect_error(kHead + "    - {id: 2, size_m: .nan, position_m: [0.4, 0, 0], orientation_xyzw: [0, 0, 0, 1]}\n",
               "tag_map.tags[0].size_m: must be a finite number");
  // Collinear corners: a degenerate quad.
  expect_error(kHead + "    - {id: 0, size_m: 0.1, corners_m: [[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0]]}\n",
               "(degenerate or not a square)");
  expect_error(kHead + "    - {id: 0, size_m: 0.1, corners_m: [[0, 0, 0], [0.1, 0, 0], [0.1, 0.12, 0], [0, 0.1, 0]]}\n",
               "not a square");
  expect_error("tag_map:\n  name: t\n  tags: []\n", "at least one tag");
}

TEST(TagMap, FormsAndKeysAreChecked) {
  expect_error(kHead + "    - {id: 0, size_m: 0.1}\n", "give either position_m + orientation_xyzw or corners_m");
  expect_error(
      kHead + "    - {id: 0, size_m: 0.1, position_m: [0, 0, 0], orientation_xyzw: [0, 0, 0, 1], colour: red}\n",
      "tag_map.tags[0].colour: unknown key");
  expect_error("tag_map:\n  name: t\n  board: 1\n  tags: []\n", "tag_map.board: unknown key");
  expect_error("tagmap: {}\n", "tagmap: unknown key");
  EXPECT_THROW(load_tag_map(kParams + "/no_such_map.yaml"), std::invalid_argument);
}

TEST(TagMap, CornerFormAndTiltedBoard) {
  // A board in the plane x = 1 facing -x (a side wall), given by corners.
  const TagMap map = parse_tag_map(
      kHead +
          "    - {id: 5, size_m: 0.1, corners_m: [[1, 0, -0.05], [1, 0, 0.05], [1, 0.1, 0.05], [1, 0.1, -0.05]]}\n"
          "    - {id: 6, size_m: 0.1, position_m: [1, 0.05, 0.3], orientation_xyzw: [0, -0.7071068, 0, 0.7071068]}\n",
      "map.yaml");
  ASSERT_EQ(map.tags.size(), 2u);
  EXPECT_NEAR((map.T_world_board.linear().col(2) - Eigen::Vector3d(-1, 0, 0)).norm(), 0, 1e-6);
  // Every corner maps into the board plane z = 0 and back.
  for (std::size_t i = 0; i < 2; ++i) {
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d board(map.corners_board_m[i][k].x(), map.corners_board_m[i][k].y(), 0.0);
      EXPECT_NEAR((map.T_world_board * board - map.tags[i].corners_world_m[k]).norm(), 0, 1e-6);
    }
  }
}

}  // namespace mpar::planar_pose
