// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::apriltag {

/// Detection in windows around the tags' predicted positions (README "Windowed detection"): a
/// frame is searched only in padded rectangles around the predicted quads, the full frame at a
/// fixed rate and whenever the windows cannot be trusted. All of it may change while running.
struct WindowSettings {
  /// Windowed detection when the caller gives predicted tags. On by default: on the pipeline's
  /// views it gives the full frame's corners (README "Windowed detection": measured difference,
  /// time saved).
  bool enabled = true;
  /// Padding around a predicted quad's bounding box, px, added to margin_fraction of its longest
  /// edge: room for prediction error. Raised to 3 threshold tiles (4 px x decimation each) so
  /// libapriltag's local threshold around the tag is the full frame's.
  double margin_px = 16.0;
  double margin_fraction = 0.25;  ///< padding as a fraction of the predicted tag's longest edge
  /// Prediction (TagPredictor): extra padding = this x the predicted corner displacement since
  /// the last frame; constant velocity errs by about the change of velocity, which grows with
  /// speed.
  double speed_margin_gain = 0.5;
  /// Every n-th frame is searched whole so tags that entered the view are found (0 = only when
  /// a window fails). 15 frames = 0.5 s at 30 Hz.
  int full_frame_every_n = 15;
  /// Windows covering more than this fraction of the image: the full frame is searched instead
  /// (about as fast, and nothing is missed).
  double max_window_fraction = 0.5;
  /// Prediction: no windows when the last detections are older than this (a gap, a reset).
  double max_prediction_age_s = 0.25;
};

/// Tuning of libapriltag. Defaults chosen on real photographs and the simulator's views
/// (bench_apriltag_detector_sweep, README "How the defaults were chosen"); each comment says what
/// the setting trades.
struct DetectorSettings {
  std::string family = "tag36h11";  ///< tag36h11 | tag25h9 | tag16h5 | tagStandard41h12
  /// Quad search on an image point-sampled down by this factor (1.5 or a whole number >= 1;
  /// libapriltag truncates other values). Higher: faster (about 1/d^2 of the search), but tags
  /// whose edge is below ~10 px x d are lost (range). Corners are refined at full resolution
  /// when refine_edges is on. With adaptive_decimation this is the lower bound.
  double quad_decimate = 1.0;
  int nthreads = 1;  ///< 1..64; a second thread does not pay on 2 shared cores
  /// Gaussian blur of the (decimated) quad-search image, px. Below 0.5 it does nothing (kernel
  /// of 1 px). More: suppresses sensor noise in the search, but merges small tags' borders
  /// (range) and biases corners when refine_edges is off.
  double quad_sigma_px = 0.0;
  /// Re-fit each quad edge on the full-resolution image along its gradient: costs little,
  /// needed for accurate corners whenever quad_decimate > 1.
  bool refine_edges = true;
  /// Local contrast (grey levels, 0..255) below which the quad search ignores a region.
  /// Higher: noise in flat areas stops producing candidate segments (speed on noisy, dark
  /// images), but faint tags (low contrast, in shadow, far) are lost. libapriltag's default is 5.
  int min_white_black_diff = 20;
  int max_hamming =
      2;  ///< bits corrected, 0..3 (more: more range on blurry tags, more false ids; 3 costs a large table)
  double decode_sharpening = 0.25;   ///< >= 0; sharpens the bit samples: helps small/blurred tags decode
  double min_decision_margin = 0.0;  ///< detections below are dropped, >= 0
  /// Choose quad_decimate per frame in [quad_decimate, quad_decimate_max] from the smallest tag
  /// of recent frames (adaptive_decimation.hpp): speed when tags are large, full range when one
  /// is small; a tag appearing far away is found at the next full-search frame.
  bool adaptive_decimation = true;
  double quad_decimate_max = 2.0;          ///< upper bound, 1.5 or whole, >= quad_decimate
  double adaptive_min_tag_edge_px = 24.0;  ///< smallest tag's edge kept on the decimated image, > 0
  int adaptive_window_frames = 10;         ///< 1..1000 frames whose smallest tag counts
  int adaptive_full_search_every = 10;     ///< every n-th frame at quad_decimate, 0..1000 (0 = never)
  WindowSettings window;                   ///< windowed detection (parameters window.*)

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of DetectorSettings (names, rules, docs, which may change while running):
/// the node's parameters, validate() and the README table come from it.
const params::Table<DetectorSettings>& detector_parameters();

/// True for the families this wrapper can create.
bool is_supported_family(const std::string& family);
std::vector<std::string> supported_families();

/// One decoded tag. Pixel coordinates use OpenCV's convention (integer = pixel centre).
struct Detection {
  std::string family;
  int id = -1;
  int hamming = 0;
  double decision_margin = 0.0;
  /// libapriltag 3 no longer computes goodness; kept 0 for apriltag_msgs compatibility.
  double goodness = 0.0;
  cv::Point2d centre_px;
  /// Tag-frame order: bottom-left, bottom-right, top-right, top-left (counter-clockwise in the
  /// tag frame with y up).
  std::array<cv::Point2d, 4> corners_px;
  /// Maps tag coordinates in [-1,1]^2 (x right, y down as printed) to OpenCV pixels.
  cv::Matx33d homography;
};

/// Where a tag is expected in the frame to detect (TagPredictor makes these).
struct PredictedTag {
  int id = -1;
  std::array<cv::Point2d, 4> corners_px;  ///< OpenCV pixels, Detection::corners_px order
  double extra_margin_px = 0.0;           ///< added to the settings' padding (prediction uncertainty)
};

/// How a frame was searched.
enum class DetectMode : std::uint8_t {
  full,      ///< the whole frame: no prediction, windowing off, or the every-n-th full frame
  windowed,  ///< only the windows around the predicted tags
  fallback,  ///< windows planned, then the whole frame (see WindowFallback)
};

/// Why a windowed frame fell back to the whole frame.
enum class WindowFallback : std::uint8_t {
  none,
  tag_missing,  ///< a predicted tag fully inside the image was not found in its window
  window_area,  ///< the windows would cover more than max_window_fraction of the image
};

/// Name of a mode or fallback for logs and benchmark tables ("full", "windowed", "fallback").
const char* to_string(DetectMode mode);
const char* to_string(WindowFallback reason);

/// One frame's detections. A bad frame gives outcome invalid_input (wrong encoding, depth,
/// channels, empty) or internal_error (libapriltag failed) instead of throwing.
struct DetectResult {
  Outcome outcome;
  std::vector<Detection> detections;
  double quad_decimate = 0.0;  ///< decimation this frame was searched with
  DetectMode mode = DetectMode::full;
  WindowFallback fallback = WindowFallback::none;
  /// The merged, clipped windows searched (also when a fallback followed); empty for full.
  std::vector<cv::Rect> windows;
};

/// The offset that converts libapriltag pixel coordinates to OpenCV's (verified by test).
inline constexpr double kApriltagToOpenCvOffsetPx = -0.5;

/// The windows detect() searches for `predicted` in an image of `image_size`: each quad's
/// bounding box padded by the settings' margin (at least 3 threshold tiles), corners snapped
/// outwards to multiples of the tile size x decimation (so libapriltag's decimation and
/// threshold tiles fall on the full frame's grid), clipped to the image, overlapping ones merged.
std::vector<cv::Rect> plan_windows(const std::vector<PredictedTag>& predicted, cv::Size image_size,
                                   const WindowSettings& settings, double quad_decimate);

/// Owns a libapriltag detector and family. Not thread-safe: use one per thread.
class Detector {
 public:
  explicit Detector(DetectorSettings settings);
  ~Detector();
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  /// `encoding` as in sensor_msgs/Image: "mono8", "bgr8" or "rgb8". With `predicted` tags and
  /// window.enabled, only padded windows around them are searched (merged where they overlap,
  /// clipped to the image; corners and homography in full-image pixels, equal to the full
  /// frame's), except every window.full_frame_every_n-th frame and on a fallback (a predicted
  /// tag inside the image not found, windows too large), which search the whole frame.
  DetectResult detect(const cv::Mat& image, const std::string& encoding,
                      const std::vector<PredictedTag>& predicted = {});

  const DetectorSettings& settings() const { return settings_; }
  /// Applies the settings marked live() in detector_parameters() from the next frame on. Throws
  /// std::invalid_argument if `settings` is invalid or differs in a setting that needs a new
  /// detector (and leaves this one unchanged).
  void update_live_settings(const DetectorSettings& settings);

 private:
  void apply_live_settings();
  /// libapriltag on `gray` (a full frame or a crop at `origin_px`), detections appended in
  /// full-image OpenCV pixels. False if libapriltag failed.
  bool run(const cv::Mat& gray, cv::Point origin_px, std::vector<Detection>& out);

  struct Impl;
  DetectorSettings settings_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpar::apriltag
