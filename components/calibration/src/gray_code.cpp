// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/gray_code.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace mpar::calibration {

namespace {

// Smallest n with 2^n >= count (count >= 2 by the table).
int bits_for(int count) {
  int n = 0;
  while ((1 << n) < count) ++n;
  return n;
}

// One bit plane of the Gray code along columns (`columns` true) or rows, with its inverse.
void append_bit_planes(const GrayCodeSettings& s, bool columns, std::vector<cv::Mat>& out) {
  const int bits = columns ? gray_code_column_bits(s) : gray_code_row_bits(s);
  for (int k = bits - 1; k >= s.skipped_low_bits; --k) {
    cv::Mat pattern(s.height_px, s.width_px, CV_8UC1);
    for (int r = 0; r < s.height_px; ++r) {
      auto* row = pattern.ptr<std::uint8_t>(r);
      for (int c = 0; c < s.width_px; ++c) {
        const unsigned code = gray_encode(static_cast<unsigned>(columns ? c : r));
        row[c] = ((code >> k) & 1u) ? 255 : 0;
      }
    }
    cv::Mat inverse = 255 - pattern;
    out.push_back(pattern);
    out.push_back(inverse);
  }
}

}  // namespace

const params::Table<GrayCodeSettings>& gray_code_parameters() {
  using S = GrayCodeSettings;
  static const params::Table<S> table = {
      params::field("width_px", &S::width_px, "px", "projector width: pattern size, codes beyond it are rejected")
          .range(2, 16384),
      params::field("height_px", &S::height_px, "px", "projector height: pattern size, codes beyond it are rejected")
          .range(2, 16384),
      params::field("min_contrast", &S::min_contrast, "",
                    "grey levels |pattern - inverse| needed to read a bit: fewer wrong bits, fewer pixels on dark "
                    "surfaces and at stripe edges")
          .above(0.0)
          .at_most(255.0),
      params::field("min_direct_range", &S::min_direct_range, "",
                    "grey levels white - black below which a pixel is in shadow or off the projected area")
          .above(0.0)
          .at_most(255.0),
      params::field("decode_stripe_edges", &S::decode_stripe_edges, "",
                    "a pixel whose one unreadable bit separates neighbouring columns (rows) gets their edge, c + 0.5; "
                    "off: invalid"),
      params::field("skipped_low_bits", &S::skipped_low_bits, "",
                    "lowest Gray code bits left out: decodes get the centre of blocks of 2^skipped_low_bits projector "
                    "px; make the finest stripe, 2^(skipped_low_bits + 1) px, >= ~1.5 camera px")
          .range(0, 6),
  };
  return table;
}

void GrayCodeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(gray_code_parameters(), *this);
  // A bit's pattern-inverse difference cannot exceed the pixel's white-black range, so a larger
  // min_contrast would make min_direct_range meaningless.
  if (std::isfinite(min_contrast) && std::isfinite(min_direct_range) && min_contrast > min_direct_range) {
    errors.push_back("min_contrast = " + params::to_string(min_contrast) + ": must be <= min_direct_range (" +
                     params::to_string(min_direct_range) + ")");
  }
  // Each axis needs at least one coded bit, or every pixel would decode to the same block.
  if (width_px >= 2 && height_px >= 2 && skipped_low_bits >= 0) {
    const int fewest_bits = std::min(gray_code_column_bits(*this), gray_code_row_bits(*this));
    if (skipped_low_bits >= fewest_bits) {
      errors.push_back("skipped_low_bits = " + std::to_string(skipped_low_bits) + ": must be < " +
                       std::to_string(fewest_bits) + " (the bits of the shorter projector axis)");
    }
  }
  params::throw_if_any(source.empty() ? "gray code settings" : source, errors);
}

int gray_code_column_bits(const GrayCodeSettings& settings) { return bits_for(settings.width_px); }
int gray_code_row_bits(const GrayCodeSettings& settings) { return bits_for(settings.height_px); }

int gray_code_pattern_count(const GrayCodeSettings& settings) {
  return 2 + 2 * (gray_code_column_bits(settings) + gray_code_row_bits(settings) - 2 * settings.skipped_low_bits);
}

unsigned gray_encode(unsigned value) { return value ^ (value >> 1); }

unsigned gray_decode(unsigned gray) {
  unsigned value = gray;
  for (unsigned shift = gray >> 1; shift != 0; shift >>= 1) value ^= shift;
  return value;
}

std::vector<cv::Mat> gray_code_patterns(const GrayCodeSettings& settings) {
  settings.validate();
  std::vector<cv::Mat> out;
  out.reserve(static_cast<std::size_t>(gray_code_pattern_count(settings)));
  out.push_back(cv::Mat(settings.height_px, settings.width_px, CV_8UC1, cv::Scalar(255)));
  out.push_back(cv::Mat(settings.height_px, settings.width_px, CV_8UC1, cv::Scalar(0)));
  append_bit_planes(settings, true, out);
  append_bit_planes(settings, false, out);
  return out;
}

}  // namespace mpar::calibration
