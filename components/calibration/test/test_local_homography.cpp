// SPDX-License-Identifier: Apache-2.0
// Local homographies on the rendered scene: sub-pixel projector coordinates of camera points, the
// outlier rejection, and the codes for points near borders, in shadow and in degenerate windows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "mpar/calibration/local_homography.hpp"
#include "structured_light_scene.hpp"

namespace mpar::calibration {
namespace {

const std::vector<cv::Point2d>& board_points() {
  // Spread over the lit area, off the pixel grid, away from the shadow (230..280, 120..170).
  static const std::vector<cv::Point2d> points = {{100.3, 80.7},  {200.5, 150.2},  {300.8, 210.4}, {150.1, 220.9},
                                                  {320.2, 100.6}, {70.75, 200.25}, {190.4, 60.1},  {250.6, 230.3}};
  return points;
}

TEST(LocalHomography, GivesTheTrueProjectorPointToSubPixel) {
  const auto& s = testing::standard_scene();
  const LocalHomographySettings settings;
  double max_error = 0.0;
  double sum_sq = 0.0;
  for (const auto& p : board_points()) {
    const ProjectorPoint q = projector_point_at(s.decode, p, settings);
    ASSERT_TRUE(q.outcome.ok()) << p << ": " << q.outcome.to_string();
    const cv::Point2d truth = testing::camera_to_projector(s.scene, p);
    const double error = std::hypot(q.projector_px.x - truth.x, q.projector_px.y - truth.y);
    std::printf(
        "camera (%.2f, %.2f): projector (%.3f, %.3f), truth (%.3f, %.3f), error %.3f px, fit rms %.3f px, "
        "%d/%d inliers\n",
        p.x, p.y, q.projector_px.x, q.projector_px.y, truth.x, truth.y, error, q.rms_px, q.inliers, q.valid_pixels);
    max_error = std::max(max_error, error);
    sum_sq += error * error;
    // Integer decodes of a smooth map: the fit's RMS is the quantisation (1/sqrt(12) per axis).
    EXPECT_GT(q.rms_px, 0.2);
    EXPECT_LT(q.rms_px, 0.7);
  }
  std::printf("local homography: max error %.3f px, rms %.3f px over %zu points\n", max_error,
              std::sqrt(sum_sq / board_points().size()), board_points().size());
  // Measured: max 0.014 px, rms 0.006 px (window 31 px, 961 decodes each, fit rms 0.35 px);
  // tolerance 0.05 px, about 3x the max.
  EXPECT_LT(max_error, 0.05);
}

TEST(LocalHomography, RejectsWrongDecodes) {
  const auto& s = testing::standard_scene();
  GrayCodeDecode corrupted = s.decode;
  corrupted.projector_x_px = s.decode.projector_x_px.clone();
  corrupted.projector_y_px = s.decode.projector_y_px.clone();
  // Every 7th pixel of the window gets a wrong high bit (a code 64 columns off), like a
  // reflection or a moving object would.
  const cv::Point2d p(120.4, 140.6);
  int corrupted_pixels = 0;
  for (int r = 141 - 15; r <= 141 + 15; ++r) {  // the default 31 px window around the point
    for (int c = 120 - 15; c <= 120 + 15; ++c) {
      if ((r * 31 + c) % 7 == 0 && corrupted.valid.at<std::uint8_t>(r, c)) {
        corrupted.projector_x_px.at<float>(r, c) += 64.0f;
        ++corrupted_pixels;
      }
    }
  }
  ASSERT_GT(corrupted_pixels, 80);
  const ProjectorPoint clean = projector_point_at(s.decode, p, LocalHomographySettings{});
  const ProjectorPoint q = projector_point_at(corrupted, p, LocalHomographySettings{});
  ASSERT_TRUE(q.outcome.ok()) << q.outcome.to_string();
  const cv::Point2d truth = testing::camera_to_projector(s.scene, p);
  const double error = std::hypot(q.projector_px.x - truth.x, q.projector_px.y - truth.y);
  std::printf("%d of %d window pixels corrupted: %d inliers, error %.3f px (clean %.3f px), fit rms %.3f px\n",
              corrupted_pixels, q.valid_pixels, q.inliers, error,
              std::hypot(clean.projector_px.x - truth.x, clean.projector_px.y - truth.y), q.rms_px);
  // Measured: 138 corrupted, 823 inliers (all corrupted rejected), error 0.004 px.
  EXPECT_LT(error, 0.1);
  EXPECT_LE(q.inliers, q.valid_pixels - corrupted_pixels);
  EXPECT_GT(q.inliers, q.valid_pixels - corrupted_pixels - 20);
  EXPECT_LT(q.rms_px, 0.7);
  EXPECT_NEAR(q.projector_px.x, clean.projector_px.x, 0.02);
}

TEST(LocalHomography, NearTheBorderOrInShadowIsInsufficientData) {
  const auto& s = testing::standard_scene();
  const LocalHomographySettings settings;
  // The outermost projector pixels and the left edge itself: about half the window is dark.
  for (const cv::Point2d projector :
       {cv::Point2d(0.0, 100.0), cv::Point2d(-0.5, 100.0), cv::Point2d(160.0, 199.0), cv::Point2d(319.0, 0.0)}) {
    const ProjectorPoint q = projector_point_at(s.decode, testing::projector_to_camera(s.scene, projector), settings);
    EXPECT_EQ(q.outcome.code, Code::insufficient_data) << projector;
    EXPECT_LT(q.valid_pixels, settings.min_valid_fraction * q.window_pixels);
  }
  // In the shadow and off the projected area.
  EXPECT_EQ(projector_point_at(s.decode, {255.0, 145.0}, settings).outcome.code, Code::insufficient_data);
  EXPECT_EQ(projector_point_at(s.decode, {10.0, 10.0}, settings).outcome.code, Code::insufficient_data);
  EXPECT_EQ(projector_point_at(s.decode, {-500.0, 1e9}, settings).outcome.code, Code::insufficient_data);
  // A point well inside keeps working with the same settings.
  EXPECT_TRUE(projector_point_at(s.decode, {150.0, 150.0}, settings).outcome.ok());
}

GrayCodeDecode blank_decode(cv::Size size) {
  GrayCodeDecode d;
  d.projector_x_px = cv::Mat(size, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  d.projector_y_px = d.projector_x_px.clone();
  d.valid = cv::Mat::zeros(size, CV_8U);
  return d;
}

TEST(LocalHomography, DegenerateWindowsAreRefused) {
  LocalHomographySettings settings;
  settings.min_valid_fraction = 0.02;
  // Only one camera row decoded: the camera points are collinear.
  GrayCodeDecode line = blank_decode({100, 100});
  for (int c = 0; c < 100; ++c) {
    line.valid.at<std::uint8_t>(50, c) = 255;
    line.projector_x_px.at<float>(50, c) = 0.5f * c;
    line.projector_y_px.at<float>(50, c) = 10.0f;
  }
  EXPECT_EQ(projector_point_at(line, {50.0, 50.0}, settings).outcome.code, Code::degenerate);
  // The whole window sees one projector pixel.
  GrayCodeDecode spot = blank_decode({100, 100});
  spot.valid.setTo(255);
  spot.projector_x_px.setTo(12.0f);
  spot.projector_y_px.setTo(7.0f);
  EXPECT_EQ(projector_point_at(spot, {50.0, 50.0}, settings).outcome.code, Code::degenerate);
  // The whole window sees one projector column: projector points on a line.
  GrayCodeDecode column = spot;
  column.projector_y_px = cv::Mat(100, 100, CV_32F);
  for (int r = 0; r < 100; ++r) column.projector_y_px.row(r).setTo(static_cast<float>(r));
  EXPECT_EQ(projector_point_at(column, {50.0, 50.0}, settings).outcome.code, Code::degenerate);
}

TEST(LocalHomography, InvalidInput) {
  const auto& s = testing::standard_scene();
  const LocalHomographySettings settings;
  EXPECT_EQ(projector_point_at(s.decode, {std::nan(""), 3.0}, settings).outcome.code, Code::invalid_input);
  EXPECT_EQ(projector_point_at(GrayCodeDecode{}, {100.0, 100.0}, settings).outcome.code, Code::invalid_input);
  GrayCodeDecode wrong = s.decode;
  wrong.projector_x_px = cv::Mat(10, 10, CV_32F, cv::Scalar(0));
  EXPECT_EQ(projector_point_at(wrong, {100.0, 100.0}, settings).outcome.code, Code::invalid_input);
  LocalHomographySettings even;
  even.window_px = 30;
  EXPECT_THROW(projector_point_at(s.decode, {100.0, 100.0}, even), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::calibration
