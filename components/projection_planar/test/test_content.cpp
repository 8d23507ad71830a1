// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <stdexcept>

#include "mpar/projection_planar/content.hpp"

namespace mpar::projection_planar {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;

std::array<Eigen::Vector3d, 4> rect(double x0, double y0, double x1, double y1) {
  // Image TL, TR, BR, BL on the wall, seen from the front (+z), y up.
  return {Eigen::Vector3d(x0, y1, 0), Eigen::Vector3d(x1, y1, 0), Eigen::Vector3d(x1, y0, 0),
          Eigen::Vector3d(x0, y0, 0)};
}

std::string expect_error(const std::string& yaml, const std::string& needle) {
  try {
    parse_content(yaml, "content.yaml", kParams);
    ADD_FAILURE() << "expected an error containing '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("content.yaml"), std::string::npos) << e.what();
    return e.what();
  }
  return {};
}

const std::string kPattern = "pattern: {type: checkerboard, width_px: 40, height_px: 20, cell_px: 10}";

std::string item(const std::string& name, const std::string& corners, const std::string& source = kPattern) {
  return "    - name: " + name + "\n      " + source + "\n      corners_world_m: " + corners + "\n";
}

const std::string kHead = "content:\n  items:\n";

}  // namespace

TEST(Content, LoadsShippedContent) {
  const Content content = load_content(kParams + "/content_planar.yaml");
  EXPECT_EQ(content.frame_id, "world");
  ASSERT_EQ(content.items.size(), 4u);
  EXPECT_EQ(content.items[0].name, "door_d101");
  EXPECT_EQ(content.items[0].image_bgr.cols, 240);
  EXPECT_EQ(content.items[0].image_bgr.rows, 300);
  for (const auto& it : content.items) {
    EXPECT_TRUE(it.T_world_plane.isApprox(Eigen::Isometry3d::Identity(), 1e-12)) << it.name;
    EXPECT_EQ(it.image_bgr.type(), CV_8UC3);
    // H_l^w takes the image's outer corners to the world corners.
    const double w = it.image_bgr.cols, h = it.image_bgr.rows;
    const Eigen::Vector2d img[4] = {{-0.5, -0.5}, {w - 0.5, -0.5}, {w - 0.5, h - 0.5}, {-0.5, h - 0.5}};
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d world = (it.H_plane_image * img[k].homogeneous()).hnormalized();
      EXPECT_NEAR((world - it.corners_world_m[k].head<2>()).norm(), 0.0, 1e-12) << it.name << " " << k;
    }
    // Clear of the tag strip, above it.
    for (const auto& c : it.corners_world_m) {
      EXPECT_GE(c.y(), 0.15 - 1e-12) << it.name;
      EXPECT_LE(c.y(), 0.36 + 1e-12) << it.name;
      EXPECT_LE(std::abs(c.x()), 0.45 + 1e-12) << it.name;
    }
  }
}

TEST(Content, NonPlanarCornersAreAnError) {
  auto c = rect(0, 0, 0.2, 0.1);
  c[2].z() = 0.01;
  try {
    make_content_item("x", cv::Mat(10, 20, CV_8UC3, cv::Scalar::all(255)), c, "content.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("item 'x'.corners_world_m: non-planar"), std::string::npos) << e.what();
  }
  expect_error(kHead + item("bent", "[[0, 0.1, 0], [0.2, 0.1, 0], [0.2, 0, 0.02], [0, 0, 0]]"), "non-planar");
}

TEST(Content, SelfIntersectingOrNonConvexCornersAreAnError) {
  // Bow-tie: bottom corners swapped.
  expect_error(kHead + item("bowtie", "[[0, 0.1, 0], [0.2, 0.1, 0], [0, 0, 0], [0.2, 0, 0]]"),
               "self-intersecting (bow-tie)");
  // Dart (non-convex): one corner pushed inside.
  expect_error(kHead + item("dart", "[[0, 0.1, 0], [0.2, 0.1, 0], [0.05, 0.07, 0], [0, 0, 0]]"), "non-convex");
  // Collinear.
  expect_error(kHead + item("line", "[[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0]]"), "degenerate");
  // A plane other than the wall is fine: a side wall x = 1 read from the origin's side faces -x.
  const ContentItem side = make_content_item("side", cv::Mat(10, 20, CV_8UC3),
                                             {Eigen::Vector3d(1, 0.1, 0.0), Eigen::Vector3d(1, 0.1, 0.2),
                                              Eigen::Vector3d(1, 0, 0.2), Eigen::Vector3d(1, 0, 0.0)});
  EXPECT_NEAR((side.T_world_plane.linear().col(2) - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-9);
}

TEST(Content, DocumentErrorsAreCollected) {
  const std::string msg =
      expect_error(kHead + item("a", "[[0, 0.1, 0], [0.2, 0.1, 0], [0, 0, 0], [0.2, 0, 0]]") +
                       item("a", "[[0, 0.1, 0], [0.2, 0.1, 0], [0.2, 0, 0]]") +
                       item("c", "[[0, 0.1, 0], [0.2, 0.1, 0], [0.2, 0, 0], [0, 0, 0]]", "image: content/missing.png") +
                       item("d", "[[0, 0.1, 0], [0.2, 0.1, 0], [0.2, 0, 0], [0, 0, 0]]",
                            "pattern: {type: spiral, width_px: 10, height_px: 10}") +
                       "    - {name: e, colour: red}\n",
                   "content.items[0]: item 'a'.corners_world_m: self-intersecting");
  for (const char* needle :
       {"content.items[1].name: duplicate item name 'a'",
        "content.items[1].corners_world_m: must be a sequence of 4 points", "content.items[2].image: cannot read image",
        "missing.png", "content.items[3].pattern: type: 'spiral'", "content.items[4].colour: unknown key",
        "content.items[4]: give exactly one of image or pattern"}) {
    EXPECT_NE(msg.find(needle), std::string::npos) << needle << " in " << msg;
  }
  expect_error("content:\n  items: []\n", "content.items: required non-empty sequence");
  expect_error("stuff: 1\n", "stuff: unknown key");
  expect_error(kHead + item("n", "[[0, 0.1, 0], [0.2, .nan, 0], [0.2, 0, 0], [0, 0, 0]]"), "must be finite");
  EXPECT_THROW(load_content(kParams + "/no_such_content.yaml"), std::invalid_argument);
  EXPECT_THROW(make_content_item("empty", cv::Mat(), rect(0, 0, 1, 1)), std::invalid_argument);
}

TEST(Pattern, CheckerboardGridAndLabel) {
  PatternSpec spec;
  spec.width_px = 40;
  spec.height_px = 20;
  spec.cell_px = 10;
  const cv::Mat board = render_pattern(spec);
  EXPECT_EQ(board.at<cv::Vec3b>(5, 5), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(board.at<cv::Vec3b>(5, 15), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(board.at<cv::Vec3b>(15, 15), cv::Vec3b(255, 255, 255));
  spec.type = "grid";
  spec.line_px = 2;
  spec.color_bgr = cv::Scalar(0, 255, 0);
  const cv::Mat grid = render_pattern(spec);
  EXPECT_EQ(grid.at<cv::Vec3b>(5, 0), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(grid.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 0));
  spec.type = "label";
  EXPECT_THROW(render_pattern(spec), std::invalid_argument);  // text required
  spec.text = "A1";
  spec.width_px = 200;
  spec.height_px = 80;
  EXPECT_GT(cv::countNonZero(render_pattern(spec).reshape(1)), 100);
}

}  // namespace mpar::projection_planar
