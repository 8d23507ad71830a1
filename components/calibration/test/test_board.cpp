// SPDX-License-Identifier: Apache-2.0
// Calibration boards: the tag poster's corners as board points, detected in a rendered camera view
// of the poster (OpenCV warps of the tag images, not the simulator) against the projected truth;
// the checkerboard's inner corners under a homography against the warped truth; negative controls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <mpar/apriltag_detector/tag_image.hpp>
#include <mpar/planar_pose/tag_map.hpp>

#include "mpar/calibration/board.hpp"

namespace mpar::calibration {
namespace {

const std::string kParams = MPAR_PARAMS_DIR;
constexpr double kDeg = M_PI / 180.0;
constexpr int kSupersample = 4;

// The rig camera (params/sim_rig.yaml): 1280 x 720, fx = fy = 605, centred.
const cv::Matx33d kCamera(605.0, 0.0, 639.5, 0.0, 605.0, 359.5, 0.0, 0.0, 1.0);

// Camera pixel x -> sub-sample x s + (s - 1) / 2: the fine grid whose blocks are the camera pixels.
cv::Matx33d to_fine() {
  const double s = kSupersample;
  return {s, 0.0, (s - 1.0) / 2.0, 0.0, s, (s - 1.0) / 2.0, 0.0, 0.0, 1.0};
}

// Averages the fine grid into camera pixels (area integration), then blur and noise like a camera.
cv::Mat to_camera(const cv::Mat& fine, double blur_sigma_px, double noise_grey, unsigned seed) {
  cv::Mat grey;
  cv::resize(fine, grey, cv::Size(fine.cols / kSupersample, fine.rows / kSupersample), 0.0, 0.0, cv::INTER_AREA);
  grey.convertTo(grey, CV_32F);
  if (blur_sigma_px > 0.0) cv::GaussianBlur(grey, grey, cv::Size(0, 0), blur_sigma_px);
  cv::Mat noise(grey.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_grey);
  grey += noise;
  cv::Mat out;
  grey.convertTo(out, CV_8U);
  return out;
}

// The board plane (z = 0) -> camera pixels: K [r1 r2 t].
cv::Matx33d board_to_camera(const Eigen::Isometry3d& T_camera_board) {
  const Eigen::Matrix3d R = T_camera_board.linear();
  const Eigen::Vector3d t = T_camera_board.translation();
  const cv::Matx33d Rt(R(0, 0), R(0, 1), t.x(), R(1, 0), R(1, 1), t.y(), R(2, 0), R(2, 1), t.z());
  return kCamera * Rt;
}

Eigen::Vector2d project(const Eigen::Isometry3d& T_camera_board, const Eigen::Vector3d& board_m) {
  const Eigen::Vector3d X = T_camera_board * board_m;
  return {kCamera(0, 0) * X.x() / X.z() + kCamera(0, 2), kCamera(1, 1) * X.y() / X.z() + kCamera(1, 2)};
}

Eigen::Isometry3d poster_pose(double z_m, double rx_deg, double ry_deg, double rz_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // The camera looks along +z with y down; the poster's y is up and its z faces the camera.
  T.linear() =
      (Eigen::AngleAxisd(rz_deg * kDeg, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(ry_deg * kDeg, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rx_deg * kDeg, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.02, -0.01, z_m);
  return T;
}

// The tags of `map` as the camera sees the poster at T_camera_board: each tag's cell image (one
// pixel per cell) warped through cell edges -> board metres -> camera, point-sampled on the fine
// grid over a white poster. `extra` adds tags not in the map at board positions of their own.
struct ExtraTag {
  int id;
  Eigen::Vector2d centre_board_m;
  double size_m;
};

cv::Mat render_poster(const planar_pose::TagMap& map, const Eigen::Isometry3d& T_camera_board,
                      const std::vector<ExtraTag>& extra = {}) {
  cv::Mat fine(720 * kSupersample, 1280 * kSupersample, CV_8UC1, cv::Scalar(255));
  const apriltag::TagLayout layout = apriltag::tag_layout(map.family);
  const double b0 = layout.border_start_cells, b1 = b0 + layout.width_at_border_cells;
  // Apriltag corner order as printed (y down in the cell image): bottom-left, bottom-right,
  // top-right, top-left of the detected square, in cell-edge coordinates.
  const cv::Point2f square_cells[4] = {
      {float(b0), float(b1)}, {float(b1), float(b1)}, {float(b1), float(b0)}, {float(b0), float(b0)}};
  const cv::Matx33d cell_pixel_to_edge(1.0, 0.0, 0.5, 0.0, 1.0, 0.5, 0.0, 0.0, 1.0);
  auto draw = [&](int id, const std::array<Eigen::Vector2d, 4>& corners_board_m) {
    cv::Point2f board[4];
    for (int k = 0; k < 4; ++k) board[k] = cv::Point2f(float(corners_board_m[k].x()), float(corners_board_m[k].y()));
    const cv::Matx33d board_from_edges(cv::getPerspectiveTransform(square_cells, board));
    const cv::Matx33d H = to_fine() * board_to_camera(T_camera_board) * board_from_edges * cell_pixel_to_edge;
    // Warped into the tag's bounding box only: the whole fine image per tag would take seconds.
    const cv::Mat cells = apriltag::tag_cells(map.family, id);
    std::vector<cv::Point2d> outline = {
        {-0.5, -0.5}, {cells.cols - 0.5, -0.5}, {cells.cols - 0.5, cells.rows - 0.5}, {-0.5, cells.rows - 0.5}};
    cv::perspectiveTransform(outline, outline, cv::Mat(H));
    std::vector<cv::Point> outline_px;
    for (const auto& p : outline) outline_px.emplace_back(int(std::floor(p.x)) - 2, int(std::floor(p.y)) - 2);
    for (const auto& p : outline) outline_px.emplace_back(int(std::ceil(p.x)) + 2, int(std::ceil(p.y)) + 2);
    const cv::Rect box = cv::boundingRect(outline_px) & cv::Rect(cv::Point(0, 0), fine.size());
    if (box.area() == 0) return;
    const cv::Matx33d shift(1.0, 0.0, -box.x, 0.0, 1.0, -box.y, 0.0, 0.0, 1.0);
    cv::Mat roi = fine(box);
    cv::warpPerspective(cells, roi, cv::Mat(shift * H), box.size(), cv::INTER_NEAREST, cv::BORDER_TRANSPARENT);
  };
  for (std::size_t i = 0; i < map.tags.size(); ++i) draw(map.tags[i].id, map.corners_board_m[i]);
  for (const auto& e : extra) {
    const double h = e.size_m / 2.0;
    const Eigen::Vector2d c = e.centre_board_m;
    draw(e.id, {Eigen::Vector2d(c.x() - h, c.y() - h), Eigen::Vector2d(c.x() + h, c.y() - h),
                Eigen::Vector2d(c.x() + h, c.y() + h), Eigen::Vector2d(c.x() - h, c.y() + h)});
  }
  return to_camera(fine, 0.6, 2.0, 7);
}

apriltag::DetectorSettings precise_detector() {
  apriltag::DetectorSettings s;
  s.quad_decimate = 1.0;
  s.quad_sigma_px = 0.0;
  s.adaptive_decimation = false;
  return s;
}

TEST(Board, TagPosterCornersAreBoardPoints) {
  const planar_pose::TagMap map = planar_pose::load_tag_map(kParams + "/tag_map_wall.yaml");
  const BoardModel board = board_from_tag_map(map);
  EXPECT_EQ(board.name, "wall_poster");
  ASSERT_EQ(board.ids.size(), 56u);
  ASSERT_EQ(board.points_board_m.size(), 56u);
  for (std::size_t i = 0; i < map.tags.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      const int index = board.index_of(4 * map.tags[i].id + k);
      ASSERT_GE(index, 0);
      const Eigen::Vector3d& p = board.points_board_m[static_cast<std::size_t>(index)];
      EXPECT_EQ(p.z(), 0.0);
      EXPECT_NEAR((p.head<2>() - map.corners_board_m[i][static_cast<std::size_t>(k)]).norm(), 0.0, 1e-12);
    }
  }
  // The wall is the world plane z = 0 with x right and y up: tag 0 is centred at (-0.45, 0.075)
  // and its bottom-left corner (apriltag corner 0) is 5 cm left and below.
  const Eigen::Vector3d bl = board.points_board_m[static_cast<std::size_t>(board.index_of(tag_corner_id(0, 0)))];
  EXPECT_NEAR(bl.x(), -0.50, 1e-9);
  EXPECT_NEAR(bl.y(), 0.025, 1e-9);
  EXPECT_EQ(board.index_of(4 * 14), -1);
  EXPECT_EQ(board.index_of(-1), -1);
}

TEST(Board, TagCornersFromARenderedPosterMatchTheProjectedTruth) {
  const planar_pose::TagMap map = planar_pose::load_tag_map(kParams + "/tag_map_wall.yaml");
  const BoardModel board = board_from_tag_map(map);
  apriltag::Detector detector(precise_detector());
  double worst_px = 0.0;
  for (const Eigen::Isometry3d& T :
       {poster_pose(1.0, 0.0, 0.0, 0.0), poster_pose(0.9, 20.0, -25.0, 8.0), poster_pose(1.3, -30.0, 15.0, -12.0)}) {
    // A tag that is not on the poster (id 30, below it) must be ignored.
    const cv::Mat image = render_poster(map, T, {{30, Eigen::Vector2d(0.0, -0.25), 0.10}});
    const apriltag::DetectResult found = detector.detect(image, "mono8");
    ASSERT_TRUE(found.outcome.ok()) << found.outcome.to_string();
    ASSERT_EQ(found.detections.size(), 15u);
    const BoardDetection d = board_points_from_tags(board, found.detections, image.size());
    ASSERT_TRUE(d.outcome.ok()) << d.outcome.to_string();
    EXPECT_EQ(d.image_size, image.size());
    ASSERT_EQ(d.ids.size(), 56u);
    ASSERT_EQ(d.camera_px.size(), 56u);
    double sum_sq = 0.0, max_px = 0.0;
    for (std::size_t i = 0; i < d.ids.size(); ++i) {
      const int index = board.index_of(d.ids[i]);
      ASSERT_GE(index, 0) << d.ids[i];
      const Eigen::Vector2d truth = project(T, board.points_board_m[static_cast<std::size_t>(index)]);
      const double e = (d.camera_px[i] - truth).norm();
      sum_sq += e * e;
      max_px = std::max(max_px, e);
    }
    std::printf("tag poster at %.2f m: 56 corners, error RMS %.3f px, max %.3f px\n", T.translation().z(),
                std::sqrt(sum_sq / 56.0), max_px);
    worst_px = std::max(worst_px, max_px);
  }
  // Measured: max 0.26 px over the three poses (RMS 0.08-0.11 px); tolerance 0.75 px, ~3x.
  EXPECT_LT(worst_px, 0.75);
}

apriltag::Detection fake_detection(int id, double x0) {
  apriltag::Detection d;
  d.family = "tag36h11";
  d.id = id;
  d.corners_px = {cv::Point2d(x0, 50.0), cv::Point2d(x0 + 20.0, 50.0), cv::Point2d(x0 + 20.0, 30.0),
                  cv::Point2d(x0, 30.0)};
  return d;
}

TEST(Board, TagDetectionsThatAreNotTheBoardsAreLeftOut) {
  const BoardModel board = board_from_tag_map(planar_pose::load_tag_map(kParams + "/tag_map_wall.yaml"));
  const cv::Size size(1280, 720);
  // Nothing detected, and only tags of other boards: the board is not in view.
  EXPECT_EQ(board_points_from_tags(board, {}, size).outcome.code, Code::insufficient_data);
  const BoardDetection other = board_points_from_tags(board, {fake_detection(20, 10), fake_detection(99, 60)}, size);
  EXPECT_EQ(other.outcome.code, Code::insufficient_data);
  EXPECT_TRUE(other.ids.empty());
  // Tag 3 seen twice (a reflection, a second print) cannot be assigned: both dropped, tag 5 kept.
  const BoardDetection twice =
      board_points_from_tags(board, {fake_detection(3, 10), fake_detection(3, 200), fake_detection(5, 400)}, size);
  ASSERT_TRUE(twice.outcome.ok());
  ASSERT_EQ(twice.ids.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(twice.ids[static_cast<std::size_t>(k)], tag_corner_id(5, k));
    EXPECT_EQ(twice.camera_px[static_cast<std::size_t>(k)].x(), fake_detection(5, 400).corners_px[k].x);
  }
  // A tag of another family with a board id is not the board's.
  apriltag::Detection other_family = fake_detection(4, 10);
  other_family.family = "tag25h9";
  EXPECT_EQ(board.family, "tag36h11");
  EXPECT_EQ(board_points_from_tags(board, {other_family}, size).outcome.code, Code::insufficient_data);
  // A NaN corner and a missing image size are malformed input.
  apriltag::Detection broken = fake_detection(2, 10);
  broken.corners_px[1].x = std::nan("");
  EXPECT_EQ(board_points_from_tags(board, {broken}, size).outcome.code, Code::invalid_input);
  EXPECT_EQ(board_points_from_tags(board, {fake_detection(2, 10)}, cv::Size()).outcome.code, Code::invalid_input);
  // A rendered frame without the poster.
  apriltag::Detector detector(precise_detector());
  const cv::Mat blank =
      to_camera(cv::Mat(720 * kSupersample, 1280 * kSupersample, CV_8UC1, cv::Scalar(180)), 0.6, 2.0, 3);
  const apriltag::DetectResult none = detector.detect(blank, "mono8");
  ASSERT_TRUE(none.outcome.ok());
  EXPECT_EQ(board_points_from_tags(board, none.detections, blank.size()).outcome.code, Code::insufficient_data);
}

TEST(Board, CheckerboardModelIsRowMajorFromTheTopLeftWithYUp) {
  const BoardModel b = checkerboard_board(9, 6, 0.025);
  ASSERT_EQ(b.ids.size(), 54u);
  EXPECT_EQ(b.index_of(0), 0);
  EXPECT_EQ(b.index_of(53), 53);
  EXPECT_EQ(b.index_of(54), -1);
  // Point (row 2, col 3): id 2 * 9 + 3 = 21, 3 squares right and 2 down (y up: negative).
  const Eigen::Vector3d p = b.points_board_m[static_cast<std::size_t>(b.index_of(21))];
  EXPECT_NEAR(p.x(), 0.075, 1e-12);
  EXPECT_NEAR(p.y(), -0.050, 1e-12);
  EXPECT_EQ(p.z(), 0.0);
  EXPECT_THROW(checkerboard_board(1, 6, 0.025), std::invalid_argument);
  EXPECT_THROW(checkerboard_board(9, 6, 0.0), std::invalid_argument);
  EXPECT_THROW(checkerboard_board(9, 6, std::nan("")), std::invalid_argument);
}

// A printed checkerboard of (cols + 1) x (rows + 1) squares of `square_px` with a white margin of
// one square, one pixel per print pixel.
cv::Mat checkerboard_print(int inner_cols, int inner_rows, int square_px) {
  cv::Mat print((inner_rows + 3) * square_px, (inner_cols + 3) * square_px, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r <= inner_rows; ++r) {
    for (int c = 0; c <= inner_cols; ++c) {
      if ((r + c) % 2 == 0) {
        print(cv::Rect((c + 1) * square_px, (r + 1) * square_px, square_px, square_px)).setTo(0);
      }
    }
  }
  return print;
}

// Inner corner (row, col) in print pixel coordinates (OpenCV convention: the edge between pixels
// k - 1 and k is at k - 0.5).
cv::Point2d print_corner(int row, int col, int square_px) {
  return {(col + 2) * square_px - 0.5, (row + 2) * square_px - 0.5};
}

cv::Point2d apply(const cv::Matx33d& H, cv::Point2d p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

// The print seen by a 640 x 480 camera through `print_to_camera`, over a grey background.
cv::Mat render_checkerboard(const cv::Mat& print, const cv::Matx33d& print_to_camera, unsigned seed) {
  cv::Mat fine(480 * kSupersample, 640 * kSupersample, CV_8UC1, cv::Scalar(120));
  cv::warpPerspective(print, fine, cv::Mat(to_fine() * print_to_camera), fine.size(), cv::INTER_LINEAR,
                      cv::BORDER_TRANSPARENT);
  return to_camera(fine, 0.7, 2.0, seed);
}

// Print corners -> a camera quad: turned, keystoned.
cv::Matx33d print_to_camera(const cv::Mat& print, const std::array<cv::Point2f, 4>& quad) {
  const float w = static_cast<float>(print.cols) - 0.5f, h = static_cast<float>(print.rows) - 0.5f;
  const cv::Point2f src[4] = {{-0.5f, -0.5f}, {w, -0.5f}, {w, h}, {-0.5f, h}};
  return cv::Matx33d(cv::getPerspectiveTransform(src, quad.data()));
}

TEST(Board, CheckerboardCornersUnderAHomographyMatchTheTruth) {
  const int cols = 9, rows = 6, square_px = 40;
  const cv::Mat print = checkerboard_print(cols, rows, square_px);
  const std::vector<std::array<cv::Point2f, 4>> quads = {
      {{{90.0f, 70.0f}, {560.0f, 95.0f}, {540.0f, 420.0f}, {110.0f, 400.0f}}},     // turned ~3 deg, keystone
      {{{150.0f, 40.0f}, {520.0f, 120.0f}, {470.0f, 450.0f}, {60.0f, 350.0f}}},    // turned ~15 deg
      {{{200.0f, 150.0f}, {430.0f, 140.0f}, {440.0f, 310.0f}, {190.0f, 330.0f}}},  // small: ~14 px squares
  };
  double worst_px = 0.0;
  unsigned seed = 21;
  for (const auto& quad : quads) {
    const cv::Matx33d H = print_to_camera(print, quad);
    const cv::Mat image = render_checkerboard(print, H, seed++);
    const BoardDetection d = detect_checkerboard(image, cols, rows);
    ASSERT_TRUE(d.outcome.ok()) << d.outcome.to_string();
    EXPECT_EQ(d.image_size, image.size());
    ASSERT_EQ(d.ids.size(), static_cast<std::size_t>(cols * rows));
    double sum_sq = 0.0, max_px = 0.0;
    for (std::size_t i = 0; i < d.ids.size(); ++i) {
      // ids are checkerboard_board's: row-major from the printed top-left.
      ASSERT_EQ(d.ids[i], static_cast<int>(i));
      const cv::Point2d truth = apply(H, print_corner(d.ids[i] / cols, d.ids[i] % cols, square_px));
      const double e = std::hypot(d.camera_px[i].x() - truth.x, d.camera_px[i].y() - truth.y);
      sum_sq += e * e;
      max_px = std::max(max_px, e);
    }
    std::printf("checkerboard %dx%d: error RMS %.3f px, max %.3f px\n", cols, rows, std::sqrt(sum_sq / d.ids.size()),
                max_px);
    worst_px = std::max(worst_px, max_px);
  }
  // Measured: max 0.05 px; tolerance 0.15 px, ~3x.
  EXPECT_LT(worst_px, 0.15);
}

TEST(Board, CheckerboardNegativeControls) {
  const int cols = 9, rows = 6, square_px = 40;
  const cv::Mat print = checkerboard_print(cols, rows, square_px);
  // Absent: only the grey background.
  const cv::Mat empty_scene = render_checkerboard(
      print, print_to_camera(print, {{{-900.0f, -900.0f}, {-800.0f, -900.0f}, {-800.0f, -800.0f}, {-900.0f, -800.0f}}}),
      5);
  EXPECT_EQ(detect_checkerboard(empty_scene, cols, rows).outcome.code, Code::insufficient_data);
  // Partly out of view: a third of the board beyond the right edge.
  const cv::Mat cut = render_checkerboard(
      print, print_to_camera(print, {{{300.0f, 70.0f}, {800.0f, 70.0f}, {800.0f, 420.0f}, {300.0f, 420.0f}}}), 6);
  EXPECT_EQ(detect_checkerboard(cut, cols, rows).outcome.code, Code::insufficient_data);
  // (A board of another size is refused as well, but findChessboardCorners' full search takes ~5 s
  // for that in 640 x 480 here: not repeated in this test.)
  const cv::Mat good = render_checkerboard(
      print, print_to_camera(print, {{{90.0f, 70.0f}, {560.0f, 95.0f}, {540.0f, 420.0f}, {110.0f, 400.0f}}}), 8);
  ASSERT_TRUE(detect_checkerboard(good, cols, rows).outcome.ok());
  // Wrong image types and sizes.
  cv::Mat bgr;
  cv::cvtColor(good, bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(detect_checkerboard(bgr, cols, rows).outcome.code, Code::invalid_input);
  cv::Mat mono16;
  good.convertTo(mono16, CV_16U, 256.0);
  EXPECT_EQ(detect_checkerboard(mono16, cols, rows).outcome.code, Code::invalid_input);
  EXPECT_EQ(detect_checkerboard(cv::Mat(), cols, rows).outcome.code, Code::invalid_input);
  EXPECT_EQ(detect_checkerboard(good, 1, rows).outcome.code, Code::invalid_input);
}

}  // namespace
}  // namespace mpar::calibration
