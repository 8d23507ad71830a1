// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

namespace mpar::apriltag {

/// Bounds and target of the per-frame choice of quad_decimate (DetectorSettings::adaptive_*).
struct AdaptiveDecimationSettings {
  double min_decimate = 1.0;          ///< lower bound (DetectorSettings::quad_decimate)
  double max_decimate = 2.0;          ///< upper bound
  double min_tag_edge_px = 24.0;      ///< smallest tag's shortest edge kept on the decimated image
  int window_frames = 10;             ///< recent frames whose smallest tag counts
  int full_search_every_frames = 10;  ///< every n-th frame at min_decimate (new far tags); 0 = never
};

/// libapriltag decimates by 1.5 or by a whole factor (it truncates 2.5 to 2): the decimations it
/// really applies between `lo` and `hi`, ascending.
std::vector<double> effective_decimations(double lo, double hi);

/// Chooses quad_decimate for the next frame from the tag sizes of recent frames: the largest
/// effective decimation at which the smallest recent tag keeps `min_tag_edge_px`, within the
/// bounds. Falls back to the lower bound when the last frame found no tag, found fewer tags than
/// the frame before it, or every `full_search_every_frames` frames, so that tags the coarse search
/// would miss are picked up. Deterministic; not thread-safe.
class DecimationChooser {
 public:
  explicit DecimationChooser(AdaptiveDecimationSettings settings);

  /// Decimation to use for the next frame.
  double next() const;
  /// Records the shortest edge (px, full image) of every tag found in the frame just detected.
  void observe(const std::vector<double>& tag_edges_px);

 private:
  AdaptiveDecimationSettings settings_;
  std::vector<double> steps_;
  std::deque<double> smallest_edge_px_;  // per recent frame; <= 0 when the frame found no tag
  std::uint64_t frames_ = 0;
  std::size_t last_count_ = 0, previous_count_ = 0;
};

}  // namespace mpar::apriltag
