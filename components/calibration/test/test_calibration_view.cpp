// SPDX-License-Identifier: Apache-2.0
// Calibration views on the rendered structured-light scene (structured_light_scene.hpp, OpenCV
// warps): a checkerboard drawn in the scene plane is detected in the camera, its corners get
// projector pixels from the Gray code decode, and those are compared with the scene's true
// camera -> projector mapping. Negative controls: dark projector, too few points, a decode of
// another size, a projector of another resolution; the settings table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <mpar/apriltag_detector/tag_image.hpp>
#include <mpar/planar_pose/tag_map.hpp>
#include <mpar/testing/readme_parameters.hpp>

#include "mpar/calibration/calibration_view.hpp"
#include "structured_light_scene.hpp"

namespace mpar::calibration {
namespace {

constexpr int kCols = 7, kRows = 5, kSquarePx = 40;  // the print: inner corners, print pixels per square
constexpr int kSupersample = 4;

// (cols + 1) x (rows + 1) squares with a white margin of one square; 0 black, 255 white.
cv::Mat checkerboard_print() {
  cv::Mat print((kRows + 3) * kSquarePx, (kCols + 3) * kSquarePx, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r <= kRows; ++r) {
    for (int c = 0; c <= kCols; ++c) {
      if ((r + c) % 2 == 0) print(cv::Rect((c + 1) * kSquarePx, (r + 1) * kSquarePx, kSquarePx, kSquarePx)).setTo(0);
    }
  }
  return print;
}

// Print pixels -> camera pixels: the board lies in the scene plane over most of the lit area,
// turned by ~4 deg, ~28 camera px per square. Its corners cross the scene's shadow (230..280 x
// 120..170), so some board points cannot get a projector pixel.
cv::Matx33d print_to_camera(const cv::Mat& print) {
  const float w = static_cast<float>(print.cols) - 0.5f, h = static_cast<float>(print.rows) - 0.5f;
  const cv::Point2f src[4] = {{-0.5f, -0.5f}, {w, -0.5f}, {w, h}, {-0.5f, h}};
  const cv::Point2f dst[4] = {{52.0f, 40.0f}, {345.0f, 60.0f}, {335.0f, 262.0f}, {40.0f, 246.0f}};
  return cv::Matx33d(cv::getPerspectiveTransform(src, dst));
}

cv::Point2d apply(const cv::Matx33d& H, cv::Point2d p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

// The true camera pixel of inner corner `id` (checkerboard_board ids).
cv::Point2d true_corner_px(int id) {
  const cv::Point2d print_px((id % kCols + 2) * kSquarePx - 0.5, (id / kCols + 2) * kSquarePx - 0.5);
  return apply(print_to_camera(checkerboard_print()), print_px);
}

// A print's reflectance seen by the camera through print_to_camera (area-integrated), 1 outside
// the print: black `black_albedo`, white 1.
cv::Mat print_albedo(const cv::Mat& print, const cv::Matx33d& to_camera, cv::Size camera_size, double black_albedo) {
  const double s = kSupersample;
  const cv::Matx33d to_fine(s, 0.0, (s - 1.0) / 2.0, 0.0, s, (s - 1.0) / 2.0, 0.0, 0.0, 1.0);
  cv::Mat fine;
  cv::warpPerspective(print, fine, cv::Mat(to_fine * to_camera),
                      cv::Size(camera_size.width * kSupersample, camera_size.height * kSupersample), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::Mat reflectance;
  fine.convertTo(reflectance, CV_32F, (1.0 - black_albedo) / 255.0, black_albedo);
  cv::Mat out;
  cv::resize(reflectance, out, camera_size, 0.0, 0.0, cv::INTER_AREA);
  return out;
}

// The camera image a board is detected in (projector white, ambient light): the print on the
// scene plane, blurred and noisy like the scene's frames.
cv::Mat print_image(const cv::Mat& print, const cv::Matx33d& to_camera, cv::Size camera_size) {
  cv::Mat grey = print_albedo(print, to_camera, camera_size, 0.1) * 200.0f;
  cv::GaussianBlur(grey, grey, cv::Size(0, 0), 0.8);
  cv::Mat noise(grey.size(), CV_32F);
  cv::RNG rng(31);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
  grey += noise;
  cv::Mat out;
  grey.convertTo(out, CV_8U);
  return out;
}

cv::Mat board_albedo(cv::Size camera_size, double black_albedo) {
  const cv::Mat print = checkerboard_print();
  return print_albedo(print, print_to_camera(print), camera_size, black_albedo);
}

cv::Mat board_image(cv::Size camera_size) {
  const cv::Mat print = checkerboard_print();
  return print_image(print, print_to_camera(print), camera_size);
}

struct Errors {
  double rms_px = 0.0, max_px = 0.0;        // projector_px vs the truth at the true corner
  double lh_rms_px = 0.0, lh_max_px = 0.0;  // projector_px vs the truth at the detected camera_px
  // The same over the fully lit points: windows without shadow (the others are fitted one-sided).
  double lit_max_px = 0.0, lit_lh_max_px = 0.0;
  int lit = 0;
};

Errors projector_errors(const testing::StandardScene& s, const ViewCapture& v,
                        const std::function<cv::Point2d(int)>& true_camera_px = true_corner_px) {
  Errors e;
  double sum = 0.0, lh_sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < v.view.points.size(); ++i) {
    const BoardObservation& o = v.view.points[i];
    if (!o.projector_px) continue;
    const cv::Point2d truth = testing::camera_to_projector(s.scene, true_camera_px(o.id));
    const cv::Point2d at_detected = testing::camera_to_projector(s.scene, {o.camera_px->x(), o.camera_px->y()});
    const double err = std::hypot(o.projector_px->x() - truth.x, o.projector_px->y() - truth.y);
    const double lh = std::hypot(o.projector_px->x() - at_detected.x, o.projector_px->y() - at_detected.y);
    if (testing::fully_lit(s, {o.camera_px->x(), o.camera_px->y()}, 2.0, 16)) {
      e.lit_max_px = std::max(e.lit_max_px, err);
      e.lit_lh_max_px = std::max(e.lit_lh_max_px, lh);
      ++e.lit;
    }
    sum += err * err;
    lh_sum += lh * lh;
    e.max_px = std::max(e.max_px, err);
    e.lh_max_px = std::max(e.lh_max_px, lh);
    ++n;
  }
  e.rms_px = n ? std::sqrt(sum / n) : 0.0;
  e.lh_rms_px = n ? std::sqrt(lh_sum / n) : 0.0;
  return e;
}

// Every board point fully lit (15 camera px, half the window, outside the shadow and 2 projector px
// inside the projected area) gets a projector pixel; every one inside the shadow does not.
void expect_point_outcomes_follow_the_light(const testing::StandardScene& s, const ViewCapture& v) {
  ASSERT_EQ(v.point_outcomes.size(), v.view.points.size());
  for (std::size_t i = 0; i < v.view.points.size(); ++i) {
    const cv::Point2d p(v.view.points[i].camera_px->x(), v.view.points[i].camera_px->y());
    if (testing::fully_lit(s, p, 2.0, 16)) {
      EXPECT_TRUE(v.point_outcomes[i].ok()) << p << ": " << v.point_outcomes[i].to_string();
      EXPECT_TRUE(v.view.points[i].projector_px.has_value()) << p;
    }
    if (s.scene.shadow.contains(cv::Point(static_cast<int>(p.x), static_cast<int>(p.y)))) {
      EXPECT_EQ(v.point_outcomes[i].code, Code::insufficient_data) << p;
      EXPECT_FALSE(v.view.points[i].projector_px.has_value()) << p;
    }
  }
}

TEST(CalibrationView, BoardPointsGetTheirTrueProjectorPixels) {
  const auto& s = testing::standard_scene();
  const BoardModel board = checkerboard_board(kCols, kRows, 0.03);
  const BoardDetection detection = detect_checkerboard(board_image(s.scene.camera_size), kCols, kRows);
  ASSERT_TRUE(detection.outcome.ok()) << detection.outcome.to_string();
  const ViewCapture v = make_calibration_view(board, detection, s.decode, ViewSettings{});
  ASSERT_TRUE(v.outcome.ok()) << v.outcome.to_string();
  EXPECT_EQ(v.board_points, kCols * kRows);
  ASSERT_EQ(v.view.points.size(), static_cast<std::size_t>(kCols * kRows));
  for (const auto& o : v.view.points) {
    ASSERT_TRUE(o.camera_px.has_value());
    const int index = board.index_of(o.id);
    ASSERT_GE(index, 0);
    EXPECT_EQ(o.board_m, board.points_board_m[static_cast<std::size_t>(index)]);
  }
  expect_point_outcomes_follow_the_light(s, v);
  const Errors e = projector_errors(s, v);
  std::printf(
      "plain plane: %d of %d board points with a projector pixel; error vs truth RMS %.3f px, max %.3f px; local "
      "homography alone RMS %.3f px, max %.3f px; %d fully lit: max %.3f px, local homography alone %.3f px\n",
      v.projector_points, v.board_points, e.rms_px, e.max_px, e.lh_rms_px, e.lh_max_px, e.lit, e.lit_max_px,
      e.lit_lh_max_px);
  // Measured: 33 of 35 (2 in the shadow); error vs truth RMS 0.052 px, max 0.132 px (the camera
  // corner's error, ~0.9 projector px per camera px, plus the fit); local homography alone max
  // 0.082 px, at points whose window the shadow cuts; over the 24 fully lit points max 0.062 px,
  // local homography alone 0.012 px. Tolerances ~3x.
  EXPECT_GE(v.projector_points, 31);
  EXPECT_LT(v.projector_points, kCols * kRows);  // the shadow costs points
  EXPECT_GE(e.lit, 20);
  EXPECT_LT(e.max_px, 0.4);
  EXPECT_LT(e.lh_max_px, 0.25);
  EXPECT_LT(e.lit_max_px, 0.2);
  EXPECT_LT(e.lit_lh_max_px, 0.04);
}

// The printed board's reflectance applied to a scene's frames (after their blur and noise).
std::vector<cv::Mat> with_print(const std::vector<cv::Mat>& frames, const cv::Mat& albedo) {
  std::vector<cv::Mat> out;
  for (const auto& f : frames) {
    cv::Mat grey;
    f.convertTo(grey, CV_32F);
    grey = grey.mul(albedo);
    cv::Mat frame;
    grey.convertTo(frame, CV_8U);
    out.push_back(frame);
  }
  return out;
}

TEST(CalibrationView, BoardTextureOnThePlaneStillDecodes) {
  // The patterns fall on the printed board itself: black squares reflect 20 % (pattern contrast
  // 5 x lower), and the windows of the corners straddle the albedo edges. (Applied after the
  // scene's blur and noise: an approximation of the optics, not a model.)
  const auto& s = testing::standard_scene();
  const std::vector<cv::Mat> frames = with_print(s.frames, board_albedo(s.scene.camera_size, 0.2));
  const GrayCodeDecode decode = decode_gray_code(s.gray, frames);
  ASSERT_TRUE(decode.outcome.ok()) << decode.outcome.to_string();
  const BoardModel board = checkerboard_board(kCols, kRows, 0.03);
  const BoardDetection detection = detect_checkerboard(board_image(s.scene.camera_size), kCols, kRows);
  ASSERT_TRUE(detection.outcome.ok());
  const ViewCapture v = make_calibration_view(board, detection, decode, ViewSettings{});
  ASSERT_TRUE(v.outcome.ok()) << v.outcome.to_string();
  expect_point_outcomes_follow_the_light(s, v);
  const Errors e = projector_errors(s, v);
  std::printf(
      "printed board in the patterns: decoded %d px; %d of %d board points; error vs truth RMS %.3f px, max %.3f px; "
      "local homography alone RMS %.3f px, max %.3f px; %d fully lit: max %.3f px, local homography alone %.3f px\n",
      decode.decoded_pixels, v.projector_points, v.board_points, e.rms_px, e.max_px, e.lh_rms_px, e.lh_max_px, e.lit,
      e.lit_max_px, e.lit_lh_max_px);
  // Measured: 79 069 pixels decoded (plain plane: see the README); 33 of 35 board points; error vs
  // truth RMS 0.048 px, max 0.120 px; local homography alone max 0.064 px; fully lit max 0.070 px,
  // local homography alone 0.014 px. Tolerances ~3x.
  EXPECT_GE(v.projector_points, 31);
  EXPECT_LT(e.max_px, 0.4);
  EXPECT_LT(e.lh_max_px, 0.2);
  EXPECT_LT(e.lit_max_px, 0.2);
  EXPECT_LT(e.lit_lh_max_px, 0.045);
}

TEST(CalibrationView, SimSamplingWithCoarseCodes) {
  // The sim rig's ~2.5 projector px per camera px: the lowest 2 Gray bits are not shown
  // (skipped_low_bits 2, 4-pixel blocks) and the local homography's outlier threshold passes a
  // correct block decode (4 px, as test_gray_code's coarse local homography test). Camera corner
  // errors now count ~2.5 x in the projector.
  ViewSettings settings;
  settings.local_homography.outlier_threshold_px = 4.0;
  const BoardModel board = checkerboard_board(kCols, kRows, 0.03);
  for (const double blur_px : {0.5, 1.5}) {
    const auto& s = testing::coarse_scene(2, blur_px);
    const BoardDetection detection = detect_checkerboard(board_image(s.scene.camera_size), kCols, kRows);
    ASSERT_TRUE(detection.outcome.ok());
    for (const bool print : {false, true}) {
      const GrayCodeDecode decode =
          print ? decode_gray_code(s.gray, with_print(s.frames, board_albedo(s.scene.camera_size, 0.2))) : s.decode;
      ASSERT_TRUE(decode.outcome.ok());
      const ViewCapture v = make_calibration_view(board, detection, decode, settings);
      ASSERT_TRUE(v.outcome.ok()) << v.outcome.to_string();
      expect_point_outcomes_follow_the_light(s, v);
      const Errors e = projector_errors(s, v);
      std::printf(
          "sim sampling, blur %.1f px%s: %d of %d board points; error vs truth RMS %.3f px, max %.3f px; local "
          "homography alone max %.3f px; %d fully lit: max %.3f px, alone %.3f px\n",
          blur_px, print ? ", print in the patterns" : "", v.projector_points, v.board_points, e.rms_px, e.max_px,
          e.lh_max_px, e.lit, e.lit_max_px, e.lit_lh_max_px);
      // Measured (blur 0.5 / 1.5, plain; with the print alike): 33 of 35 points; max 0.22 / 0.75 px,
      // local homography alone 0.055 / 0.63 px, both largest where the shadow cuts the window; fully
      // lit max 0.19-0.22 px, alone 0.039-0.067 px. Tolerances ~3x.
      EXPECT_GE(v.projector_points, 31);
      EXPECT_LT(e.max_px, 2.0);
      EXPECT_LT(e.lit_max_px, 0.6);
      EXPECT_LT(e.lit_lh_max_px, 0.25);
    }
  }
  // A stricter window (90 % decoded) refuses the points the shadow cuts and keeps the fully lit.
  ViewSettings strict = settings;
  strict.local_homography.min_valid_fraction = 0.9;
  const auto& s = testing::coarse_scene(2, 1.5);
  const ViewCapture v = make_calibration_view(
      board, detect_checkerboard(board_image(s.scene.camera_size), kCols, kRows), s.decode, strict);
  ASSERT_TRUE(v.outcome.ok()) << v.outcome.to_string();
  expect_point_outcomes_follow_the_light(s, v);
  const Errors e = projector_errors(s, v);
  std::printf("sim sampling, blur 1.5 px, min_valid_fraction 0.9: %d of %d board points; max %.3f px, alone %.3f px\n",
              v.projector_points, v.board_points, e.max_px, e.lh_max_px);
  // Measured: 31 of 35 (2 more refused), max 0.221 px (was 0.748), alone 0.168 px.
  EXPECT_GE(v.projector_points, 29);
  EXPECT_LT(v.projector_points, 33);
  EXPECT_LT(e.max_px, 0.6);
}

// The tag poster (params/tag_map_wall.yaml) printed at 4 print px per mm with a 5 cm white margin:
// board (x, y) m -> print px. Its tags are ~32 camera px in the scene.
constexpr double kPosterPxPerM = 4000.0;
cv::Point2d poster_print_px(const Eigen::Vector3d& board_m) {
  return {(board_m.x() + 0.55) * kPosterPxPerM - 0.5, (0.175 - board_m.y()) * kPosterPxPerM - 0.5};
}

cv::Mat poster_print(const planar_pose::TagMap& map) {
  cv::Mat print(static_cast<int>(0.35 * kPosterPxPerM), static_cast<int>(1.1 * kPosterPxPerM), CV_8UC1,
                cv::Scalar(255));
  const apriltag::TagLayout layout = apriltag::tag_layout(map.family);
  const float b0 = static_cast<float>(layout.border_start_cells);
  const float b1 = b0 + static_cast<float>(layout.width_at_border_cells);
  // The detected square's corners in cell-edge coordinates, apriltag order as printed (y down).
  const cv::Point2f square[4] = {{b0, b1}, {b1, b1}, {b1, b0}, {b0, b0}};
  const cv::Matx33d pixel_to_edge(1.0, 0.0, 0.5, 0.0, 1.0, 0.5, 0.0, 0.0, 1.0);
  for (std::size_t i = 0; i < map.tags.size(); ++i) {
    cv::Point2f corners[4];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d& c = map.corners_board_m[i][static_cast<std::size_t>(k)];
      const cv::Point2d p = poster_print_px({c.x(), c.y(), 0.0});
      corners[k] = cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y));
    }
    const cv::Matx33d H = cv::Matx33d(cv::getPerspectiveTransform(square, corners)) * pixel_to_edge;
    cv::warpPerspective(apriltag::tag_cells(map.family, map.tags[i].id), print, cv::Mat(H), print.size(),
                        cv::INTER_NEAREST, cv::BORDER_TRANSPARENT);
  }
  return print;
}

TEST(CalibrationView, TagPosterCornersGetTheirProjectorPixels) {
  // The poster as the sim's wall shows it, on the coarse (sim-sampling) scene, its print in the
  // patterns too; corners from apriltag detections of the camera image.
  const planar_pose::TagMap map = planar_pose::load_tag_map(std::string(MPAR_PARAMS_DIR) + "/tag_map_wall.yaml");
  const BoardModel board = board_from_tag_map(map);
  const cv::Mat print = poster_print(map);
  const float w = static_cast<float>(print.cols) - 0.5f, h = static_cast<float>(print.rows) - 0.5f;
  const cv::Point2f src[4] = {{-0.5f, -0.5f}, {w, -0.5f}, {w, h}, {-0.5f, h}};
  const cv::Point2f dst[4] = {{24.0f, 92.0f}, {385.0f, 104.0f}, {380.0f, 222.0f}, {20.0f, 208.0f}};
  const cv::Matx33d to_camera(cv::getPerspectiveTransform(src, dst));
  const auto& s = testing::coarse_scene(2, 0.5);
  apriltag::DetectorSettings detector_settings;
  detector_settings.adaptive_decimation = false;
  apriltag::Detector detector(detector_settings);
  const apriltag::DetectResult tags = detector.detect(print_image(print, to_camera, s.scene.camera_size), "mono8");
  ASSERT_TRUE(tags.outcome.ok());
  EXPECT_EQ(tags.detections.size(), 14u);
  const BoardDetection detection = board_points_from_tags(board, tags.detections, s.scene.camera_size);
  ASSERT_TRUE(detection.outcome.ok()) << detection.outcome.to_string();
  ViewSettings settings;
  settings.local_homography.outlier_threshold_px = 4.0;
  const GrayCodeDecode decode =
      decode_gray_code(s.gray, with_print(s.frames, print_albedo(print, to_camera, s.scene.camera_size, 0.2)));
  const ViewCapture v = make_calibration_view(board, detection, decode, settings);
  ASSERT_TRUE(v.outcome.ok()) << v.outcome.to_string();
  expect_point_outcomes_follow_the_light(s, v);
  auto truth = [&](int id) {
    return apply(to_camera, poster_print_px(board.points_board_m[static_cast<std::size_t>(board.index_of(id))]));
  };
  double camera_max_px = 0.0;
  for (const auto& o : v.view.points) {
    const cv::Point2d t = truth(o.id);
    camera_max_px = std::max(camera_max_px, std::hypot(o.camera_px->x() - t.x, o.camera_px->y() - t.y));
  }
  const Errors e = projector_errors(s, v, truth);
  std::printf(
      "tag poster, sim sampling: %d of %d corners with a projector pixel; camera corner max %.3f px; projector "
      "error RMS %.3f px, max %.3f px; local homography alone max %.3f px; %d fully lit: max %.3f px, alone %.3f px\n",
      v.projector_points, v.board_points, camera_max_px, e.rms_px, e.max_px, e.lh_max_px, e.lit, e.lit_max_px,
      e.lit_lh_max_px);
  // Measured: 54 of 56 (2 in the shadow); camera corners max 0.086 px; projector RMS 0.132 px, max
  // 0.217 px (the camera corner's error x ~2.5), local homography alone max 0.052 px. Tolerances ~3x.
  EXPECT_GE(v.projector_points, 50);
  EXPECT_LT(camera_max_px, 0.26);
  EXPECT_LT(e.max_px, 0.65);
  EXPECT_LT(e.lh_max_px, 0.17);
}

TEST(CalibrationView, RefusedViews) {
  const auto& s = testing::standard_scene();
  const BoardModel board = checkerboard_board(kCols, kRows, 0.03);
  const BoardDetection detection = detect_checkerboard(board_image(s.scene.camera_size), kCols, kRows);
  ASSERT_TRUE(detection.outcome.ok());

  // Projector off: every frame the same grey decodes nothing (the decode is insufficient_data but
  // has its maps), so no board point gets a projector pixel.
  const std::vector<cv::Mat> dark(s.frames.size(), cv::Mat(s.scene.camera_size, CV_8UC1, cv::Scalar(40)));
  const GrayCodeDecode nothing = decode_gray_code(s.gray, dark);
  ASSERT_EQ(nothing.outcome.code, Code::insufficient_data);
  const ViewCapture off = make_calibration_view(board, detection, nothing, ViewSettings{});
  EXPECT_EQ(off.outcome.code, Code::insufficient_data);
  EXPECT_EQ(off.board_points, kCols * kRows);
  EXPECT_EQ(off.projector_points, 0);
  ASSERT_EQ(off.point_outcomes.size(), static_cast<std::size_t>(kCols * kRows));
  for (const auto& o : off.point_outcomes) EXPECT_EQ(o.code, Code::insufficient_data);

  // More points needed than the board has: board not in view (the points are still reported).
  ViewSettings strict;
  strict.min_board_points = kCols * kRows + 1;
  const ViewCapture few = make_calibration_view(board, detection, s.decode, strict);
  EXPECT_EQ(few.outcome.code, Code::insufficient_data);
  EXPECT_EQ(few.board_points, kCols * kRows);
  // Projector points fewer than needed, board points enough: 33 decoded (2 in the shadow), 34 needed.
  ViewSettings lit;
  lit.min_board_points = 34;
  const ViewCapture shadowed = make_calibration_view(board, detection, s.decode, lit);
  EXPECT_EQ(shadowed.outcome.code, Code::insufficient_data);
  EXPECT_EQ(shadowed.board_points, kCols * kRows);
  EXPECT_LT(shadowed.projector_points, 34);

  // The detection failed: the board is not in view.
  const BoardDetection absent =
      detect_checkerboard(cv::Mat(s.scene.camera_size, CV_8UC1, cv::Scalar(128)), kCols, kRows);
  ASSERT_EQ(absent.outcome.code, Code::insufficient_data);
  EXPECT_EQ(make_calibration_view(board, absent, s.decode, ViewSettings{}).outcome.code, Code::insufficient_data);

  // A decode of another camera size than the board image, and a detection without a size.
  BoardDetection other_size = detection;
  other_size.image_size = cv::Size(640, 480);
  const ViewCapture mismatch = make_calibration_view(board, other_size, s.decode, ViewSettings{});
  EXPECT_EQ(mismatch.outcome.code, Code::invalid_input);
  EXPECT_TRUE(mismatch.view.points.empty());
  BoardDetection no_size = detection;
  no_size.image_size = cv::Size();
  EXPECT_EQ(make_calibration_view(board, no_size, s.decode, ViewSettings{}).outcome.code, Code::invalid_input);
  // Points of another board.
  EXPECT_EQ(make_calibration_view(checkerboard_board(4, 4, 0.03), detection, s.decode, ViewSettings{}).outcome.code,
            Code::invalid_input);
  // Invalid settings throw (configuration error), including the nested local homography's rules.
  ViewSettings even;
  even.local_homography.window_px = 30;
  EXPECT_THROW(make_calibration_view(board, detection, s.decode, even), std::invalid_argument);
}

TEST(CalibrationView, ProjectorSizeMustMatchThePatterns) {
  GrayCodeSettings gray;  // 1920 x 1080
  planar_pose::CameraInfo projector;
  projector.camera_name = "rig_projector";
  projector.width_px = 1920;
  projector.height_px = 1080;
  EXPECT_TRUE(check_projector_size(gray, projector).ok());
  projector.width_px = 1280;
  projector.height_px = 720;
  EXPECT_EQ(check_projector_size(gray, projector).code, Code::invalid_input);
  projector.width_px = 1920;
  projector.height_px = 1200;
  EXPECT_EQ(check_projector_size(gray, projector).code, Code::invalid_input);
  EXPECT_EQ(check_projector_size(gray, planar_pose::CameraInfo{}).code, Code::invalid_input);
}

TEST(CalibrationView, SettingsTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "calibration_view",
                                                        params::markdown_table(view_parameters())));
  EXPECT_NO_THROW(ViewSettings{}.validate());
  EXPECT_TRUE(params::violations(view_parameters(), ViewSettings{}).empty());
  // The nested local homography's defaults are its own struct's.
  const auto* window = params::find(view_parameters(), "local_homography.window_px");
  ASSERT_NE(window, nullptr);
  EXPECT_EQ(std::get<std::int64_t>(window->get(ViewSettings{})), LocalHomographySettings{}.window_px);
  ViewSettings v;
  v.min_board_points = 3;
  EXPECT_THROW(v.validate(), std::invalid_argument);
  v = ViewSettings{};
  v.local_homography.window_px = 32;  // even: the local homography's cross-field rule
  EXPECT_THROW(v.validate(), std::invalid_argument);
  v = ViewSettings{};
  v.local_homography.min_valid_fraction = 0.0;
  EXPECT_THROW(v.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::calibration
