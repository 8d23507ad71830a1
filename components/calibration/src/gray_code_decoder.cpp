// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "mpar/calibration/gray_code.hpp"

namespace mpar::calibration {

namespace {

std::string size_text(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

// Why the frames cannot be decoded, or empty when they can.
std::string frame_problem(const GrayCodeSettings& s, const std::vector<cv::Mat>& frames) {
  const int expected = gray_code_pattern_count(s);
  if (static_cast<int>(frames.size()) != expected) {
    return std::to_string(frames.size()) + " camera frames, but a " + std::to_string(s.width_px) + "x" +
           std::to_string(s.height_px) + " projector's sequence has " + std::to_string(expected) +
           " (white, black, pattern and inverse per bit)";
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const cv::Mat& f = frames[i];
    if (f.empty()) return "camera frame " + std::to_string(i) + " is empty";
    if (f.type() != CV_8UC1) {
      return "camera frame " + std::to_string(i) + " has OpenCV type " + std::to_string(f.type()) +
             "; the decoder takes mono8 (CV_8UC1)";
    }
    if (f.size() != frames[0].size()) {
      return "camera frame " + std::to_string(i) + " is " + size_text(f) + ", frame 0 is " + size_text(frames[0]);
    }
  }
  return {};
}

enum class AxisResult { decoded, edge, ambiguous, out_of_range };

// Projector coordinate of block b of 2^skip pixels along an axis of `extent` pixels: the centre
// of its pixels inside the projector (b itself when skip is 0).
float block_centre(unsigned b, int skip, int extent) {
  const unsigned first = b << skip;
  const unsigned last = std::min(((b + 1u) << skip), static_cast<unsigned>(extent)) - 1u;
  return 0.5f * static_cast<float>(first + last);
}

// Reads the `bits` bit planes (pattern, inverse) of one axis starting at frame `first` at column c
// of the current rows, most significant bit first, into a projector coordinate. The planes code
// the block index b = coordinate >> skip (the Gray code of b is the Gray code of the coordinate
// shifted by skip).
AxisResult read_axis(const std::vector<const std::uint8_t*>& rows, int first, int bits, int skip, int c,
                     int min_contrast, int extent, bool edges, float& coordinate) {
  unsigned gray = 0;
  int unreadable = 0;
  int unreadable_bit = -1;
  for (int k = 0; k < bits; ++k) {
    const int d = static_cast<int>(rows[static_cast<std::size_t>(first + 2 * k)][c]) -
                  static_cast<int>(rows[static_cast<std::size_t>(first + 2 * k + 1)][c]);
    gray <<= 1;
    if (std::abs(d) < min_contrast) {
      ++unreadable;
      unreadable_bit = bits - 1 - k;
    } else if (d > 0) {
      gray |= 1u;
    }
  }
  // Blocks that start inside the projector; the last may be partial.
  const unsigned blocks = (static_cast<unsigned>(extent) + (1u << skip) - 1u) >> skip;
  if (unreadable == 0) {
    const unsigned v = gray_decode(gray);
    if (v >= blocks) return AxisResult::out_of_range;
    coordinate = block_centre(v, skip, extent);
    return AxisResult::decoded;
  }
  if (unreadable > 1 || !edges) return AxisResult::ambiguous;
  // Flipping Gray bit k flips binary bits k..0: the two readings are neighbours only when the
  // pixel sits on the edge where that bit changes; anywhere else the bit is just too faint.
  const unsigned v0 = gray_decode(gray);
  const unsigned v1 = gray_decode(gray | (1u << unreadable_bit));
  const unsigned lo = std::min(v0, v1);
  if (std::max(v0, v1) - lo != 1) return AxisResult::ambiguous;
  if (lo + 1 >= blocks) return AxisResult::out_of_range;
  // The edge between blocks lo and lo + 1: x = (lo + 1) 2^skip - 0.5 (lo + 0.5 when skip is 0).
  coordinate = static_cast<float>((lo + 1u) << skip) - 0.5f;
  return AxisResult::edge;
}

}  // namespace

GrayCodeDecode decode_gray_code(const GrayCodeSettings& settings, const std::vector<cv::Mat>& camera_frames) {
  settings.validate();
  GrayCodeDecode out;
  const std::string problem = frame_problem(settings, camera_frames);
  if (!problem.empty()) {
    out.outcome = Outcome::failure(Code::invalid_input, problem);
    return out;
  }
  const cv::Size size = camera_frames[0].size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.projector_x_px = cv::Mat(size, CV_32F, cv::Scalar(nan));
  out.projector_y_px = cv::Mat(size, CV_32F, cv::Scalar(nan));
  out.valid = cv::Mat::zeros(size, CV_8U);

  // Coded bits per axis: the skipped low bits have no frames.
  const int skip = settings.skipped_low_bits;
  const int column_bits = gray_code_column_bits(settings) - skip;
  const int row_bits = gray_code_row_bits(settings) - skip;
  // Frames hold whole grey levels: a difference passes when it reaches ceil(threshold).
  const int min_contrast = static_cast<int>(std::ceil(settings.min_contrast));
  const int min_direct = static_cast<int>(std::ceil(settings.min_direct_range));
  std::vector<const std::uint8_t*> rows(camera_frames.size());
  for (int r = 0; r < size.height; ++r) {
    for (std::size_t i = 0; i < camera_frames.size(); ++i) rows[i] = camera_frames[i].ptr<std::uint8_t>(r);
    auto* x_row = out.projector_x_px.ptr<float>(r);
    auto* y_row = out.projector_y_px.ptr<float>(r);
    auto* valid_row = out.valid.ptr<std::uint8_t>(r);
    for (int c = 0; c < size.width; ++c) {
      if (static_cast<int>(rows[0][c]) - static_cast<int>(rows[1][c]) < min_direct) {
        ++out.shadow_pixels;
        continue;
      }
      float x = 0.0f;
      float y = 0.0f;
      const AxisResult column =
          read_axis(rows, 2, column_bits, skip, c, min_contrast, settings.width_px, settings.decode_stripe_edges, x);
      const AxisResult row = read_axis(rows, 2 + 2 * column_bits, row_bits, skip, c, min_contrast, settings.height_px,
                                       settings.decode_stripe_edges, y);
      if (column == AxisResult::ambiguous || row == AxisResult::ambiguous) {
        ++out.ambiguous_pixels;
        continue;
      }
      if (column == AxisResult::out_of_range || row == AxisResult::out_of_range) {
        ++out.out_of_range_pixels;
        continue;
      }
      if (column == AxisResult::edge || row == AxisResult::edge) ++out.edge_pixels;
      x_row[c] = x;
      y_row[c] = y;
      valid_row[c] = 255;
      ++out.decoded_pixels;
    }
  }
  if (out.decoded_pixels == 0) {
    out.outcome = Outcome::failure(Code::insufficient_data,
                                   "no camera pixel decoded (" + std::to_string(out.shadow_pixels) +
                                       " below min_direct_range, " + std::to_string(out.ambiguous_pixels) +
                                       " with a bit below min_contrast, " + std::to_string(out.out_of_range_pixels) +
                                       " outside the projector): is the projector on and in view?");
  }
  return out;
}

}  // namespace mpar::calibration
