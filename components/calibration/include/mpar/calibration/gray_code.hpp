// SPDX-License-Identifier: Apache-2.0
#pragma once

// Structured light by binary-reflected Gray code with inverse patterns: the projector image
// sequence and the per-pixel decoder that turns the camera frames showing it into projector
// column/row coordinates for every camera pixel. Middleware-free (OpenCV core only in the API).

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::calibration {

/// The projector the patterns are made for and the decoder's per-pixel thresholds. Each comment
/// says what the setting trades.
struct GrayCodeSettings {
  /// Projector resolution, px (params/calibration/projector.yaml). The patterns have this size and
  /// a decoded code outside it is rejected.
  int width_px = 1920;
  int height_px = 1080;
  /// Grey levels by which a bit's pattern and its inverse must differ in a camera pixel for the bit
  /// to be read (> 0). Higher: fewer wrong bits from noise and inter-reflections, but pixels on
  /// dark surfaces and right at stripe edges are dropped. Must not exceed min_direct_range.
  double min_contrast = 8.0;
  /// Grey levels by which the all-white frame must exceed the all-black one (> 0): below it a
  /// pixel is in shadow or off the projected area. Higher: rejects dim, grazing surfaces earlier.
  double min_direct_range = 20.0;
  /// A camera pixel right on a stripe edge reads that edge's bit below min_contrast. When it is the
  /// only unreadable bit of its axis and its two readings are neighbouring columns c and c + 1
  /// (rows likewise), the pixel sees their shared edge and gets x = c + 0.5. Off: every pixel with
  /// an unreadable bit is invalid, which at about one camera pixel per projector pixel drops ~20 %
  /// of the lit pixels (measured, README). Any other unreadable bit always makes the pixel invalid.
  bool decode_stripe_edges = true;
  /// Lowest Gray code bits left out of the sequence, [0, 6]: a decoded pixel gets the centre of its
  /// block of 2^skipped_low_bits projector columns (rows), and the finest pattern (Gray bit s)
  /// has stripes of 2^(s + 1) projector pixels (the first 2^s). Set it so the finest stripe covers
  /// >= ~1.5 camera pixels: a camera pixel that averages a stripe and its neighbour reads that bit
  /// below min_contrast, so bits finer than the camera resolves only lose pixels (README). The
  /// local homography recovers sub-pixel coordinates from the blocks. At least one bit per axis
  /// must remain.
  int skipped_low_bits = 0;

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of GrayCodeSettings: validate() and the README table come from it.
const params::Table<GrayCodeSettings>& gray_code_parameters();

/// Bits that code every column: ceil(log2(width_px)). Likewise rows.
int gray_code_column_bits(const GrayCodeSettings& settings);
int gray_code_row_bits(const GrayCodeSettings& settings);

/// Number of projector images in the sequence: 2 + 2 x (column bits + row bits - 2 x skipped_low_bits).
int gray_code_pattern_count(const GrayCodeSettings& settings);

/// The binary-reflected Gray code of `value`, and back.
unsigned gray_encode(unsigned value);
unsigned gray_decode(unsigned gray);

/// The projector images, mono8 (CV_8UC1, width_px x height_px, 0 or 255), in the order the
/// decoder expects the camera frames: all-white, all-black, then for each column bit from the most
/// significant down to bit skipped_low_bits the pattern (255 where the Gray code of the column has
/// the bit set) and its inverse, then likewise for each row bit. Throws std::invalid_argument for
/// invalid settings.
std::vector<cv::Mat> gray_code_patterns(const GrayCodeSettings& settings);

/// What the decoder made of the camera frames. Projector coordinates follow OpenCV's pixel
/// convention: projector column c covers x in [c - 0.5, c + 0.5), so a decoded pixel gets the
/// centre of the projector pixel it sees, x = c and y = r, or, on a stripe edge
/// (decode_stripe_edges), the edge between two pixels, x = c + 0.5. With s = skipped_low_bits > 0
/// the decoder reads block b = column >> s and gives the block's centre, x = b 2^s + (2^s - 1) / 2
/// (the centre of its columns inside the projector for a last, partial block), or on a stripe
/// edge the blocks' shared edge, x = (b + 1) 2^s - 0.5.
struct GrayCodeDecode {
  /// invalid_input: wrong number of frames, empty frame, frames of different sizes or types, a type
  /// other than CV_8UC1; insufficient_data: no camera pixel decodes (projector off, covered, all in
  /// shadow or over-exposed). ok otherwise, however few pixels decode (see the counts).
  Outcome outcome;
  cv::Mat projector_x_px;  ///< CV_32F, camera size: projector column (block) centre, NaN where not decoded
  cv::Mat projector_y_px;  ///< CV_32F, camera size: projector row (block) centre, NaN where not decoded
  cv::Mat valid;           ///< CV_8U, camera size: 255 where decoded, 0 elsewhere
  int decoded_pixels = 0;
  int edge_pixels = 0;          ///< of the decoded, those on a stripe edge (between two blocks)
  int shadow_pixels = 0;        ///< white - black below min_direct_range
  int ambiguous_pixels = 0;     ///< lit, but a bit's |pattern - inverse| below min_contrast (not an edge)
  int out_of_range_pixels = 0;  ///< all bits read, but the code is beyond the projector size
};

/// Decodes camera frames that show gray_code_patterns(settings), in that order. Never throws on bad
/// frames (the outcome says what is wrong); throws std::invalid_argument for invalid settings.
GrayCodeDecode decode_gray_code(const GrayCodeSettings& settings, const std::vector<cv::Mat>& camera_frames);

}  // namespace mpar::calibration
