// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpar/apriltag_detector/detector.hpp"

namespace mpar::apriltag {

const params::Table<DetectorSettings>& detector_parameters() {
  using S = DetectorSettings;
  static const params::Table<S> table = {
      params::field("family", &S::family, "", "tag family to decode").one_of(supported_families()),
      params::field("quad_decimate", &S::quad_decimate, "",
                    "quad search on an image decimated by this factor (1.5 or whole): faster, but tags below "
                    "~10 px x factor are lost; lower bound when adaptive")
          .at_least(1.0),
      params::field("nthreads", &S::nthreads, "", "detector threads; a second one does not pay on 2 shared cores")
          .range(1, 64),
      params::field("quad_sigma_px", &S::quad_sigma_px, "px",
                    "blur of the quad-search image (< 0.5 = off): less noise, fewer small tags")
          .at_least(0.0)
          .live(),
      params::field("refine_edges", &S::refine_edges, "",
                    "re-fit quad edges on the full image: accurate corners when decimating")
          .live(),
      params::field(
          "min_white_black_diff", &S::min_white_black_diff, "",
          "grey-level contrast below which the quad search ignores a region: faster on noise, loses faint tags")
          .range(0, 255)
          .live(),
      params::field("max_hamming", &S::max_hamming, "", "bits corrected: range on blurry tags against false ids")
          .range(0, 3),
      params::field("decode_sharpening", &S::decode_sharpening, "",
                    "sharpening of the bit samples: helps small, blurred tags")
          .at_least(0.0)
          .live(),
      params::field("min_decision_margin", &S::min_decision_margin, "",
                    "detections with a lower decision margin are dropped")
          .at_least(0.0)
          .live(),
      params::field("adaptive_decimation", &S::adaptive_decimation, "",
                    "choose the decimation per frame in [quad_decimate, quad_decimate_max] from recent tag sizes"),
      params::field("quad_decimate_max", &S::quad_decimate_max, "",
                    "adaptive: upper bound of the decimation (1.5 or whole, >= quad_decimate)"),
      params::field("adaptive_min_tag_edge_px", &S::adaptive_min_tag_edge_px, "px",
                    "adaptive: smallest recent tag's edge kept on the decimated image")
          .above(0.0),
      params::field("adaptive_window_frames", &S::adaptive_window_frames, "",
                    "adaptive: frames whose smallest tag counts")
          .range(1, 1000),
      params::field("adaptive_full_search_every", &S::adaptive_full_search_every, "",
                    "adaptive: every n-th frame searched at quad_decimate to find new far tags (0 = never)")
          .range(0, 1000),
      params::field("window.enabled", &S::window, &WindowSettings::enabled, "",
                    "search only padded windows around the tags predicted from the last frames")
          .live(),
      params::field("window.margin_px", &S::window, &WindowSettings::margin_px, "px",
                    "window padding around a predicted tag's bounding box (at least 3 threshold tiles)")
          .at_least(0.0)
          .live(),
      params::field("window.margin_fraction", &S::window, &WindowSettings::margin_fraction, "",
                    "window padding added as a fraction of the predicted tag's longest edge")
          .at_least(0.0)
          .live(),
      params::field("window.speed_margin_gain", &S::window, &WindowSettings::speed_margin_gain, "",
                    "window padding added per px of predicted corner motion since the last frame")
          .at_least(0.0)
          .live(),
      params::field("window.full_frame_every_n", &S::window, &WindowSettings::full_frame_every_n, "",
                    "every n-th frame searched whole to find tags entering the view (0 = only on a fallback)")
          .range(0, 100000)
          .live(),
      params::field("window.max_window_fraction", &S::window, &WindowSettings::max_window_fraction, "",
                    "windows covering more of the image than this: the whole frame is searched instead")
          .above(0.0)
          .at_most(1.0)
          .live(),
      params::field("window.max_prediction_age_s", &S::window, &WindowSettings::max_prediction_age_s, "s",
                    "no windows when the last detections are older than this")
          .above(0.0)
          .live(),
  };
  return table;
}

void DetectorSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(detector_parameters(), *this);
  // libapriltag decimates by exactly 1.5 or by the integer part of the factor.
  const auto effective = [](double d) { return d == 1.5 || d == std::floor(d); };
  if (std::isfinite(quad_decimate) && !effective(quad_decimate)) {
    errors.push_back("quad_decimate = " + params::to_string(quad_decimate) +
                     ": must be 1.5 or a whole number (libapriltag truncates other factors)");
  }
  if (adaptive_decimation && std::isfinite(quad_decimate_max) &&
      (quad_decimate_max < quad_decimate || !effective(quad_decimate_max))) {
    errors.push_back("quad_decimate_max = " + params::to_string(quad_decimate_max) +
                     ": must be 1.5 or a whole number >= quad_decimate");
  }
  params::throw_if_any(source.empty() ? "apriltag detector settings" : source, errors);
}

}  // namespace mpar::apriltag
