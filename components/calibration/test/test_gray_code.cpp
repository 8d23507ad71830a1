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
#include "mpar/calibration/local_homography.hpp"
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
  GrayCodeSettings coarse = projector(1920, 1080);
  coarse.skipped_low_bits = 2;
  EXPECT_EQ(gray_code_column_bits(coarse), 11);  // the axis still has 11 bits, two of them not shown
  EXPECT_EQ(gray_code_pattern_count(coarse), 2 + 2 * (11 + 11 - 4));
  EXPECT_EQ(static_cast<int>(gray_code_patterns(coarse).size()), 38);
}

TEST(GrayCode, SkippedLowBitsLeaveOutTheFinestPatterns) {
  GrayCodeSettings s = projector(37, 21);
  const auto full = gray_code_patterns(s);
  s.skipped_low_bits = 2;
  const auto coarse = gray_code_patterns(s);
  const int cb = gray_code_column_bits(s);  // 6, of which 4 shown
  const int rb = gray_code_row_bits(s);     // 5, of which 3 shown
  ASSERT_EQ(static_cast<int>(coarse.size()), 2 + 2 * (cb - 2 + rb - 2));
  // White, black, then the column bits 5..2 of the full sequence, then the row bits 4..2.
  std::vector<std::size_t> expected = {0, 1};
  for (int k = 0; k < cb - 2; ++k) {
    expected.push_back(static_cast<std::size_t>(2 + 2 * k));
    expected.push_back(static_cast<std::size_t>(3 + 2 * k));
  }
  for (int k = 0; k < rb - 2; ++k) {
    expected.push_back(static_cast<std::size_t>(2 + 2 * cb + 2 * k));
    expected.push_back(static_cast<std::size_t>(3 + 2 * cb + 2 * k));
  }
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    EXPECT_EQ(cv::countNonZero(coarse[i] != full[expected[i]]), 0) << "frame " << i;
  }
  // The finest column pattern (Gray bit 2) changes every 8 columns, first after 4: blocks of 4.
  const cv::Mat finest = coarse[static_cast<std::size_t>(2 + 2 * (cb - 3))].row(0);
  for (int c = 1; c < s.width_px; ++c) {
    const bool changes = finest.at<std::uint8_t>(0, c) != finest.at<std::uint8_t>(0, c - 1);
    EXPECT_EQ(changes, c % 8 == 4) << "column " << c;
  }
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

TEST(GrayCode, SkippedLowBitsDecodeToTheBlockCentre) {
  // Camera = projector: each pixel decodes to the centre of its block of 2^s columns (rows); the
  // last, partial block of the 300 columns (296..299 for s = 3 is full, 37x8 = 296) and of the 77
  // rows (72..76, s = 3) gets the centre of the pixels it has.
  for (const int skip : {1, 2, 3}) {
    GrayCodeSettings s = projector(300, 77);
    s.skipped_low_bits = skip;
    const GrayCodeDecode d = decode_gray_code(s, gray_code_patterns(s));
    ASSERT_TRUE(d.outcome.ok()) << d.outcome.to_string();
    EXPECT_EQ(d.decoded_pixels, s.width_px * s.height_px);
    EXPECT_EQ(d.edge_pixels, 0);
    const int block = 1 << skip;
    const auto centre = [&](int v, int extent) {
      const int first = v / block * block;
      const int last = std::min(first + block, extent) - 1;
      return 0.5f * static_cast<float>(first + last);
    };
    for (int r = 0; r < s.height_px; ++r) {
      for (int c = 0; c < s.width_px; ++c) {
        ASSERT_EQ(d.projector_x_px.at<float>(r, c), centre(c, s.width_px)) << "skip " << skip << " column " << c;
        ASSERT_EQ(d.projector_y_px.at<float>(r, c), centre(r, s.height_px)) << "skip " << skip << " row " << r;
      }
    }
    // A full block's centre is c 2^s + (2^s - 1) / 2.
    EXPECT_EQ(d.projector_x_px.at<float>(0, 9), static_cast<float>(9 / block * block) + (block - 1) / 2.0f);
  }
}

TEST(GrayCode, StripeEdgeBetweenCoarseBlocksGetsTheBlockEdge) {
  // A camera pixel that sees columns 7 and 8 half and half (s = 2: blocks 1 and 2): only the bit
  // that separates the blocks reads 0, and the pixel gets their shared edge, x = 2 x 4 - 0.5.
  GrayCodeSettings s = projector(64, 32);
  s.skipped_low_bits = 2;
  const auto patterns = gray_code_patterns(s);
  std::vector<cv::Mat> frames;
  for (const auto& p : patterns) {
    cv::Mat f;
    p.convertTo(f, CV_32F);
    cv::Mat mixed = 0.5 * (f.col(7) + f.col(8));
    cv::Mat out;
    mixed.convertTo(out, CV_8U);
    frames.push_back(out);
  }
  const GrayCodeDecode d = decode_gray_code(s, frames);
  ASSERT_TRUE(d.outcome.ok()) << d.outcome.to_string();
  EXPECT_EQ(d.decoded_pixels, 32);
  EXPECT_EQ(d.edge_pixels, 32);
  EXPECT_EQ(d.projector_x_px.at<float>(5, 0), 7.5f);
  EXPECT_EQ(d.projector_y_px.at<float>(5, 0), 5.5f);  // row 5 is in block 1 (rows 4..7)
}

TEST(GrayCode, InvalidSettingsThrow) {
  EXPECT_THROW(gray_code_patterns(projector(1, 200)), std::invalid_argument);
  GrayCodeSettings s = projector(320, 200);
  s.min_contrast = 30.0;
  s.min_direct_range = 20.0;  // a bit's contrast cannot exceed the direct range
  EXPECT_THROW(s.validate(), std::invalid_argument);
  EXPECT_THROW(decode_gray_code(s, {}), std::invalid_argument);
  GrayCodeSettings coarse = projector(320, 200);
  coarse.skipped_low_bits = 7;  // beyond the table's range
  EXPECT_THROW(coarse.validate(), std::invalid_argument);
  coarse.skipped_low_bits = -1;
  EXPECT_THROW(coarse.validate(), std::invalid_argument);
  coarse = projector(320, 4);  // 2 row bits: skipping both leaves no row code
  coarse.skipped_low_bits = 2;
  EXPECT_THROW(coarse.validate(), std::invalid_argument);
  coarse.skipped_low_bits = 1;
  EXPECT_NO_THROW(coarse.validate());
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

// Decoded against true projector coordinates over the fully lit area, with a stripe block of
// `block_px` projector pixels: a correct decode is within half a block of the truth (plus the
// ~0.5 px a stripe-edge pixel may be off).
struct BlockAccuracy {
  int lit = 0;
  int decoded = 0;
  int within_half_block = 0;
  double max_error_px = 0.0;
};

BlockAccuracy block_accuracy(const testing::StandardScene& s, const GrayCodeDecode& d, double block_px) {
  BlockAccuracy a;
  for (int r = 0; r < d.valid.rows; ++r) {
    for (int c = 0; c < d.valid.cols; ++c) {
      if (!testing::fully_lit(s, cv::Point2d(c, r), 3.0, 3)) continue;
      ++a.lit;
      if (!d.valid.at<std::uint8_t>(r, c)) continue;
      ++a.decoded;
      const cv::Point2d truth = testing::camera_to_projector(s.scene, cv::Point2d(c, r));
      const double ex = std::abs(d.projector_x_px.at<float>(r, c) - truth.x);
      const double ey = std::abs(d.projector_y_px.at<float>(r, c) - truth.y);
      if (ex <= 0.5 * block_px && ey <= 0.5 * block_px) ++a.within_half_block;
      a.max_error_px = std::max({a.max_error_px, ex, ey});
    }
  }
  return a;
}

// ~2.5 projector px per camera px (the sim rig). With the sim's 0.5 px blur the camera still
// resolves the finest Gray stripes (2 projector px = 0.8 camera px; measured 100 % decoded, 99.97 %
// within 0.5 px at skipped_low_bits 0). A real lens with demosaicing blurs more: at 1.5 px those
// stripes average out and nearly every pixel has more than one bit below min_contrast.
TEST(GrayCodeDecoder, FinestBitsBeyondTheCameraLeaveFewDecodes) {
  const auto& sharp = testing::coarse_scene(0, 0.5);
  const BlockAccuracy a_sharp = block_accuracy(sharp, sharp.decode, 1.0);
  const auto& s = testing::coarse_scene(0, 1.5);
  const BlockAccuracy a = block_accuracy(s, s.decode, 1.0);
  ASSERT_GT(a.lit, 60000);
  const double decoded = static_cast<double>(a.decoded) / a.lit;
  std::printf(
      "all bits, 2.5 projector px per camera px: blur 0.5 px %.2f %% decoded, %.2f %% of them within 0.5 px; "
      "blur 1.5 px %.2f %% decoded (%d ambiguous of %d lit)\n",
      100.0 * a_sharp.decoded / a_sharp.lit, 100.0 * a_sharp.within_half_block / a_sharp.decoded, 100.0 * decoded,
      s.decode.ambiguous_pixels, a.lit);
  // Measured: blur 0.5: 100.00 % decoded, 99.97 % within 0.5 px; blur 1.5: 0.11 % decoded.
  EXPECT_GT(static_cast<double>(a_sharp.within_half_block) / a_sharp.lit, 0.99);
  EXPECT_LT(decoded, 0.01);
  EXPECT_GT(s.decode.ambiguous_pixels, 60000);
}

TEST(GrayCodeDecoder, SkippedLowBitsDecodeMostLitPixelsWithinTheBlock) {
  for (const double blur_px : {0.5, 1.5}) {
    const auto& s = testing::coarse_scene(2, blur_px);
    ASSERT_TRUE(s.decode.outcome.ok()) << s.decode.outcome.to_string();
    const BlockAccuracy a = block_accuracy(s, s.decode, 4.0);
    const double decoded = static_cast<double>(a.decoded) / a.lit;
    const double within = static_cast<double>(a.within_half_block) / a.decoded;
    std::printf(
        "skipped_low_bits 2, blur %.1f px: %d lit, %.2f %% decoded (%d on edges), %.3f %% of them within 2 px, "
        "max %.2f px\n",
        blur_px, a.lit, 100.0 * decoded, s.decode.edge_pixels, 100.0 * within, a.max_error_px);
    // Measured: blur 0.5: 100.00 % decoded, 99.994 % within 2 px, max 2.03 px;
    //           blur 1.5: 100.00 % decoded, 99.70 % within 2 px, max 2.80 px.
    EXPECT_GT(decoded, 0.97) << blur_px;
    EXPECT_GT(within, 0.99) << blur_px;
    // A wrong bit is >= 4 px off; an edge pixel may be up to ~half a camera pixel (1.3 px) past
    // the block edge.
    EXPECT_LT(a.max_error_px, 3.5) << blur_px;
    EXPECT_EQ(cv::countNonZero(s.decode.valid(cv::Rect(245, 135, 30, 30))), 0);  // the shadow
  }
}

TEST(GrayCodeDecoder, LocalHomographyOnCoarseDecodesIsSubPixel) {
  // Block decodes are quantised to 4 projector px (residual RMS 4 / sqrt(12) = 1.15 px per axis),
  // so the outlier threshold must pass a correct decode up to the block's corner (2.8 px) plus an
  // edge pixel's extra half camera pixel; a wrong bit is >= 4 px off along one axis.
  LocalHomographySettings settings;
  settings.window_px = 31;
  settings.outlier_threshold_px = 4.0;
  const std::vector<cv::Point2d> points = {{100.3, 80.7},  {200.5, 150.2},  {330.8, 210.4}, {150.1, 220.9},
                                           {320.2, 100.6}, {70.75, 200.25}, {190.4, 60.1},  {210.6, 230.3}};
  for (const double blur_px : {0.5, 1.5}) {
    const auto& s = testing::coarse_scene(2, blur_px);
    double max_error = 0.0;
    double sum_sq = 0.0;
    for (const auto& p : points) {
      const ProjectorPoint q = projector_point_at(s.decode, p, settings);
      ASSERT_TRUE(q.outcome.ok()) << p << ": " << q.outcome.to_string();
      const cv::Point2d truth = testing::camera_to_projector(s.scene, p);
      const double error = std::hypot(q.projector_px.x - truth.x, q.projector_px.y - truth.y);
      max_error = std::max(max_error, error);
      sum_sq += error * error;
      EXPECT_GT(q.inliers, 900) << p;  // 961 in the window: correct block decodes are all kept
    }
    std::printf("local homography on 4 px blocks, blur %.1f px: max error %.3f px, rms %.3f px over %zu points\n",
                blur_px, max_error, std::sqrt(sum_sq / points.size()), points.size());
    // Measured (window 31 px, outlier threshold 4 px, 961 inliers): blur 0.5 max 0.033 px rms 0.023 px;
    // blur 1.5 max 0.042 px rms 0.026 px. Tolerance ~3x.
    EXPECT_LT(max_error, 0.15) << blur_px;
  }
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
