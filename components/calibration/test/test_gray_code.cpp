// SPDX-License-Identifier: Apache-2.0
// The Gray code sequence and its decoder: the patterns decode to themselves, rendered camera frames
// (gamma, ambient, albedo, blur, noise) decode to the true projector pixel, bad frames give codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "mpar/calibration/gray_code.hpp"
#include "structured_light_scene.hpp"

namespace mpar::calibration {
namespace {

GrayCodeSettings projector(int width, int height) {
  GrayCodeSettings s;
  s.width_px = width;
  s.height_px = height;
  return s;
}

TEST(GrayCode, BitsAndCount) {
  EXPECT_EQ(gray_code_column_bits(projector(1920, 1080)), 11);
  EXPECT_EQ(gray_code_row_bits(projector(1920, 1080)), 11);
  EXPECT_EQ(gray_code_pattern_count(projector(1920, 1080)), 46);
  EXPECT_EQ(gray_code_column_bits(projector(1024, 768)), 10);
  EXPECT_EQ(gray_code_column_bits(projector(1025, 768)), 11);
  EXPECT_EQ(gray_code_row_bits(projector(1025, 2)), 1);
  EXPECT_EQ(gray_code_pattern_count(projector(320, 200)), 2 + 2 * (9 + 8));
}

TEST(GrayCode, EncodeDecodeAndOneBitPerStep) {
  for (unsigned v = 0; v < 4096; ++v) {
    EXPECT_EQ(gray_decode(gray_encode(v)), v);
    if (v > 0) {
      const unsigned changed = gray_encode(v) ^ gray_encode(v - 1);
      EXPECT_EQ(changed & (changed - 1), 0u) << v;  // exactly one bit
      EXPECT_NE(changed, 0u);
    }
  }
}

TEST(GrayCode, PatternOrderAndContent) {
  const GrayCodeSettings s = projector(37, 21);
  const auto p = gray_code_patterns(s);
  ASSERT_EQ(static_cast<int>(p.size()), gray_code_pattern_count(s));
  for (const auto& m : p) {
    EXPECT_EQ(m.type(), CV_8UC1);
    EXPECT_EQ(m.size(), cv::Size(37, 21));
  }
  EXPECT_EQ(cv::countNonZero(p[0] != 255), 0);
  EXPECT_EQ(cv::countNonZero(p[1]), 0);
  const int cb = gray_code_column_bits(s);  // 6
  const int rb = gray_code_row_bits(s);     // 5
  for (int k = 0; k < cb; ++k) {
    const cv::Mat& pattern = p[static_cast<std::size_t>(2 + 2 * k)];
    const cv::Mat& inverse = p[static_cast<std::size_t>(3 + 2 * k)];
    EXPECT_EQ(cv::countNonZero(pattern + inverse != 255), 0);
    const int bit = cb - 1 - k;  // most significant first
    for (int c = 0; c < s.width_px; ++c) {
      const int expected = ((gray_encode(static_cast<unsigned>(c)) >> bit) & 1u) ? 255 : 0;
      EXPECT_EQ(pattern.at<std::uint8_t>(0, c), expected) << "bit " << bit << " column " << c;
      EXPECT_EQ(cv::countNonZero(pattern.col(c) != expected), 0);  // constant along the column
    }
  }
  for (int k = 0; k < rb; ++k) {
    const cv::Mat& pattern = p[static_cast<std::size_t>(2 + 2 * cb + 2 * k)];
    const int bit = rb - 1 - k;
    for (int r = 0; r < s.height_px; ++r) {
      const int expected = ((gray_encode(static_cast<unsigned>(r)) >> bit) & 1u) ? 255 : 0;
      EXPECT_EQ(cv::countNonZero(pattern.row(r) != expected), 0) << "bit " << bit << " row " << r;
    }
  }
}

TEST(GrayCode, PatternsDecodeToThemselves) {
  // Camera = projector, pixel for pixel: every pixel decodes to its own column and row.
  for (const auto& s : {projector(64, 32), projector(300, 77)}) {
    const GrayCodeDecode d = decode_gray_code(s, gray_code_patterns(s));
    ASSERT_TRUE(d.outcome.ok()) << d.outcome.to_string();
    EXPECT_EQ(d.decoded_pixels, s.width_px * s.height_px);
    EXPECT_EQ(d.shadow_pixels + d.ambiguous_pixels + d.out_of_range_pixels, 0);
    for (int r = 0; r < s.height_px; ++r) {
      for (int c = 0; c < s.width_px; ++c) {
        ASSERT_EQ(d.projector_x_px.at<float>(r, c), static_cast<float>(c));
        ASSERT_EQ(d.projector_y_px.at<float>(r, c), static_cast<float>(r));
        ASSERT_EQ(d.valid.at<std::uint8_t>(r, c), 255);
      }
    }
  }
}

TEST(GrayCode, InvalidSettingsThrow) {
  EXPECT_THROW(gray_code_patterns(projector(1, 200)), std::invalid_argument);
  GrayCodeSettings s = projector(320, 200);
  s.min_contrast = 30.0;
  s.min_direct_range = 20.0;  // a bit's contrast cannot exceed the direct range
  EXPECT_THROW(s.validate(), std::invalid_argument);
  EXPECT_THROW(decode_gray_code(s, {}), std::invalid_argument);
}

// Decoded against true projector coordinates over the fully lit area of the rendered scene.
struct Accuracy {
  int lit = 0;
  int within_half_px = 0;  // decoded, |dx| <= 0.5 and |dy| <= 0.5
  int decoded = 0;
  double max_error_px = 0.0;
};

Accuracy accuracy(const testing::StandardScene& s, const GrayCodeDecode& d) {
  Accuracy a;
  for (int r = 0; r < d.valid.rows; ++r) {
    for (int c = 0; c < d.valid.cols; ++c) {
      if (!testing::fully_lit(s, cv::Point2d(c, r), 1.0, 3)) continue;
      ++a.lit;
      if (!d.valid.at<std::uint8_t>(r, c)) continue;
      ++a.decoded;
      const cv::Point2d truth = testing::camera_to_projector(s.scene, cv::Point2d(c, r));
      const double ex = std::abs(d.projector_x_px.at<float>(r, c) - truth.x);
      const double ey = std::abs(d.projector_y_px.at<float>(r, c) - truth.y);
      if (ex <= 0.5 && ey <= 0.5) ++a.within_half_px;
      a.max_error_px = std::max({a.max_error_px, ex, ey});
    }
  }
  return a;
}

TEST(GrayCodeDecoder, RenderedFramesDecodeToTheTrueProjectorPixel) {
  const auto& s = testing::standard_scene();
  ASSERT_TRUE(s.decode.outcome.ok()) << s.decode.outcome.to_string();
  const Accuracy a = accuracy(s, s.decode);
  ASSERT_GT(a.lit, 40000);
  const double within = static_cast<double>(a.within_half_px) / a.lit;
  const double decoded = static_cast<double>(a.decoded) / a.lit;
  std::printf("decoder: %d lit pixels, %.2f %% decoded (%d on edges), %.3f %% within 0.5 px, max error %.2f px\n",
              a.lit, 100.0 * decoded, s.decode.edge_pixels, 100.0 * within, a.max_error_px);
  // Measured: 100.00 % decoded (15519 on stripe edges), 99.99 % within 0.5 px, max error 0.52 px.
  // A wrong bit would be >= 1 px off, so the max bounds the worst decode.
  EXPECT_GE(within, 0.95);
  EXPECT_GE(decoded, 0.98);
  EXPECT_LT(a.max_error_px, 0.75);
  // Off the projected area and in the shadow nothing decodes: no false codes from ambient light.
  EXPECT_EQ(s.decode.valid.at<std::uint8_t>(5, 5), 0);
  EXPECT_EQ(cv::countNonZero(s.decode.valid(cv::Rect(235, 125, 40, 40))), 0);
  EXPECT_GT(s.decode.shadow_pixels, 1600);
}

TEST(GrayCodeDecoder, WithoutEdgeDecodingEveryUnreadableBitInvalidatesThePixel) {
  // The strict rule: at ~1.1 camera px per projector px about a fifth of the lit pixels sit close
  // enough to some stripe edge that one bit reads below min_contrast; they are dropped, and every
  // pixel that remains is the nearest projector pixel.
  const auto& s = testing::standard_scene();
  GrayCodeSettings strict = s.gray;
  strict.decode_stripe_edges = false;
  const GrayCodeDecode d = decode_gray_code(strict, s.frames);
  ASSERT_TRUE(d.outcome.ok()) << d.outcome.to_string();
  const Accuracy a = accuracy(s, d);
  const double decoded = static_cast<double>(a.decoded) / a.lit;
  std::printf("strict decoder: %.2f %% of lit pixels decoded, %.3f %% of those within 0.5 px, max error %.2f px\n",
              100.0 * decoded, 100.0 * a.within_half_px / a.decoded, a.max_error_px);
  // Measured: 80.9 % decoded (15530 ambiguous), 99.98 % of them within 0.5 px, max 0.52 px.
  EXPECT_EQ(d.edge_pixels, 0);
  EXPECT_GT(d.ambiguous_pixels, 10000);
  EXPECT_GT(decoded, 0.70);
  EXPECT_LT(decoded, 0.90);
  EXPECT_GE(static_cast<double>(a.within_half_px) / a.decoded, 0.999);
  // The same frames with edge decoding: those pixels come back, on their edges.
  EXPECT_EQ(s.decode.edge_pixels, d.ambiguous_pixels - s.decode.ambiguous_pixels);
}

TEST(GrayCodeDecoder, ProjectorOffIsInsufficientData) {
  const auto& s = testing::standard_scene();
  const std::vector<cv::Mat> grey(s.frames.size(), cv::Mat(s.scene.camera_size, CV_8UC1, cv::Scalar(90)));
  const GrayCodeDecode d = decode_gray_code(s.gray, grey);
  EXPECT_EQ(d.outcome.code, Code::insufficient_data);
  EXPECT_EQ(d.decoded_pixels, 0);
  EXPECT_EQ(d.shadow_pixels, s.scene.camera_size.area());
  // Rendered with the projector dark: ambient and noise only.
  testing::SceneSettings dark = s.scene;
  dark.projector_gain_grey = 0.0;
  EXPECT_EQ(decode_gray_code(s.gray, testing::render_sequence(dark, gray_code_patterns(s.gray))).outcome.code,
            Code::insufficient_data);
}

TEST(GrayCodeDecoder, MalformedFramesAreInvalidInput) {
  const auto& s = testing::standard_scene();
  std::vector<cv::Mat> frames = s.frames;
  frames.pop_back();
  EXPECT_EQ(decode_gray_code(s.gray, frames).outcome.code, Code::invalid_input);
  EXPECT_EQ(decode_gray_code(s.gray, {}).outcome.code, Code::invalid_input);

  frames = s.frames;
  frames[5] = cv::Mat(s.scene.camera_size.height, s.scene.camera_size.width + 1, CV_8UC1, cv::Scalar(0));
  EXPECT_EQ(decode_gray_code(s.gray, frames).outcome.code, Code::invalid_input);

  frames = s.frames;
  cv::cvtColor(s.frames[7], frames[7], cv::COLOR_GRAY2BGR);
  EXPECT_EQ(decode_gray_code(s.gray, frames).outcome.code, Code::invalid_input);

  frames = s.frames;
  frames[3] = cv::Mat();
  const GrayCodeDecode d = decode_gray_code(s.gray, frames);
  EXPECT_EQ(d.outcome.code, Code::invalid_input);
  EXPECT_TRUE(d.valid.empty());
}

TEST(GrayCodeDecoder, SwappedMostSignificantColumnBitGivesWrongColumns) {
  // Negative control: the test above can fail. Swapping the MSB column pattern and its inverse
  // flips the MSB of the Gray code, which reflects the binary value: column c reads as
  // 2^bits - 1 - c (511 - c here), i.e. wrong by |511 - 2c| px (about half the width on
  // average), and out of range for c < 192.
  const auto& s = testing::standard_scene();
  std::vector<cv::Mat> frames = s.frames;
  std::swap(frames[2], frames[3]);
  const GrayCodeDecode d = decode_gray_code(s.gray, frames);
  ASSERT_TRUE(d.outcome.ok()) << d.outcome.to_string();
  const Accuracy a = accuracy(s, d);
  EXPECT_LT(static_cast<double>(a.within_half_px) / a.lit, 0.02);
  EXPECT_GT(d.out_of_range_pixels, 20000);
  const double reflected = (1 << gray_code_column_bits(s.gray)) - 1.0;
  double sum_error = 0.0;
  int n = 0;
  int reflections = 0;
  for (int r = 0; r < d.valid.rows; ++r) {
    for (int c = 0; c < d.valid.cols; ++c) {
      if (!d.valid.at<std::uint8_t>(r, c) || !testing::fully_lit(s, cv::Point2d(c, r), 1.0, 3)) continue;
      const double truth = testing::camera_to_projector(s.scene, cv::Point2d(c, r)).x;
      sum_error += std::abs(d.projector_x_px.at<float>(r, c) - truth);
      if (std::abs(d.projector_x_px.at<float>(r, c) - (reflected - truth)) <= 0.5) ++reflections;
      ++n;
    }
  }
  ASSERT_GT(n, 10000);
  std::printf("MSB swapped: mean column error %.1f px over %d decoded pixels, %.1f %% the reflection\n", sum_error / n,
              n, 100.0 * reflections / n);
  // Measured: mean error 61 px over the columns 192..319 that still decode (read as 319..192),
  // 100 % of them the exact reflection.
  EXPECT_GT(sum_error / n, 40.0);
  EXPECT_GT(static_cast<double>(reflections) / n, 0.95);
}

}  // namespace
}  // namespace mpar::calibration
