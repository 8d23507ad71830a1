// SPDX-License-Identifier: Apache-2.0
#pragma once

// Latency calibration (issue 15): the projector shows a change (dark <-> bright, full frame or a
// region), the camera times when it appears, and the publish -> first photon latency follows
// (refresh quantisation included). Two parts: FlipSequencer decides what the projector shows per
// camera frame and when it flips (flip moments dithered so that the onsets land at many phases of
// the camera's exposures); estimate_latency() turns the camera frames' mean grey and the flips'
// publish times into a LatencyResult. Middleware-free: plain C++ and OpenCV core.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>
#include <opencv2/core.hpp>

namespace mpar::latency_calibration {

/// What the projector shows.
enum class Level : std::uint8_t { dark, bright };

/// Everything a latency calibration run needs; defaults are for a 30 Hz camera and a 60 Hz
/// projector. Table: latency_calibration_parameters().
struct LatencySettings {
  // --- the sequence ---
  int flips = 40;                    ///< measured flips (changes of level) in a run
  int lead_in_frames = 8;            ///< frames of the first level before the first measured flip
  int hold_frames_min = 5;           ///< frames a level is held at least (must exceed the latency)
  int hold_frames_max = 7;           ///< frames a level is held at most (uniform in [min, max])
  double publish_dither_s = 0.0334;  ///< a flip's publish is delayed uniformly in [0, this) after its camera frame
  std::int64_t seed = 15;            ///< seed of the hold and dither draws (a run is repeatable)
  int dark_value = 0;                ///< projector grey of the dark level (0-255)
  int bright_value = 255;            ///< projector grey of the bright level
  /// Projector region [x, y, w, h] px that flips; all 0 = the whole frame. Outside it stays dark.
  std::vector<std::int64_t> projector_region_px{0, 0, 0, 0};
  /// Camera region [x, y, w, h] px whose mean grey is measured; all 0 = the whole frame.
  std::vector<std::int64_t> camera_region_px{0, 0, 0, 0};
  // --- the estimate ---
  double camera_exposure_s = 0.0;          ///< the camera's exposure (0 = unknown: frame-period resolution)
  double max_latency_s = 0.25;             ///< a change not seen this long after its publish counts as not seen
  double min_contrast_grey = 12.0;         ///< bright - dark grey below this: the camera does not see the change
  double partial_margin = 0.06;            ///< a frame with changed fraction in [m, 1 - m] times the onset inside it
  int min_flips_used = 8;                  ///< fewer timed flips: insufficient_data
  double max_latency_spread_s = 0.06;      ///< max - min latency above this: inconsistent onsets
  double onset_tolerance_s = 0.001;        ///< sub-frame onset vs the refresh lattice model: tolerated difference
  double max_inconsistent_fraction = 0.2;  ///< seen flips that flicker back above this fraction: quality_gate
  // --- the node ---
  std::string output_file = "latency_calibration.yaml";  ///< where the node writes the result (atomic)
  bool shutdown_when_done = true;  ///< the node asks its process to exit once the result is written

  /// Table rules + cross-field rules (hold_frames_min <= hold_frames_max, dark < bright, regions of
  /// four non-negative values); throws std::invalid_argument naming `source` and each rule.
  void validate(const std::string& source = "") const;
};

/// The parameter table of LatencySettings (one place: name, default, unit, rule, doc).
const params::Table<LatencySettings>& latency_parameters();

/// One camera frame as the estimator sees it.
struct CameraSample {
  double stamp_s = 0.0;     ///< middle of the exposure
  double exposure_s = 0.0;  ///< 0 = unknown (the frame counts as a sample at stamp_s)
  double grey = 0.0;        ///< mean grey of the measured region
};

/// One projector frame that changed the level, as published.
struct Flip {
  double published_s = 0.0;   ///< when it was published (the clock of the camera stamps)
  Level level = Level::dark;  ///< the level it shows from then on
};

/// How one flip was timed.
struct FlipTiming {
  Flip flip;
  bool seen = false;         ///< the change appeared within max_latency_s
  bool sub_frame = false;    ///< onset timed inside a partially changed exposure
  bool consistent = true;    ///< false: the camera saw it change back before the next flip
  double onset_s = 0.0;      ///< first photon (sub_frame), or the middle of [onset_min_s, onset_max_s]
  double onset_min_s = 0.0;  ///< bounds of the onset
  double onset_max_s = 0.0;
  double latency_s = 0.0;  ///< onset_s - published_s
};

/// The publish -> first photon latency of a projector, measured through the camera.
struct LatencyResult {
  Outcome outcome;  ///< ok; degraded = frame-period resolution only; else why not
  /// Mean latency over the flips used; with the refresh identified, display_lag_s + refresh_period_s / 2
  /// (the mean over publishes at uniform refresh phase, from the lattice: less spread than the sample mean).
  double publish_to_photon_s = 0.0;
  double sample_mean_s = 0.0;  ///< plain mean of the used flips' latencies
  double std_s = 0.0;          ///< standard deviation of the flips' latencies
  double min_s = 0.0;
  double max_s = 0.0;
  int flips_used = 0;             ///< flips whose latency is in the mean
  int flips_seen = 0;             ///< flips whose change the camera saw
  int flips_published = 0;        ///< measured flips that were published (the first level is not one)
  double dark_grey = 0.0;         ///< settled camera grey of the dark level
  double bright_grey = 0.0;       ///< settled camera grey of the bright level
  bool sub_frame = false;         ///< true: onsets timed inside exposures; false: bounded by frames
  double resolution_s = 0.0;      ///< per-flip timing resolution (grey noise x exposure, or half the frame gap)
  double refresh_period_s = 0.0;  ///< estimated projector refresh period, NaN if the data do not show it
  double display_lag_s = 0.0;     ///< refresh -> first photon (min latency bound), NaN without the period
  std::string refresh_note;       ///< why the refresh period is NaN (empty when estimated)
  std::vector<FlipTiming> flips;  ///< every published measured flip
};

/// What the projector shows in answer to one camera frame.
struct SequencerStep {
  Level level = Level::dark;
  bool flip = false;             ///< a new level (the first frame of a run is one: it sets the first level)
  bool measured = false;         ///< a flip the estimator times (every flip but the first)
  double publish_delay_s = 0.0;  ///< delay the publish of a flip by this (dither)
  bool finished = false;         ///< the run is over: nothing more to show (level is the last)
};

/// Decides per camera frame which level the projector shows: lead_in_frames of dark, then flips
/// after a hold drawn uniformly in [hold_frames_min, hold_frames_max] frames, each published with a
/// delay drawn uniformly in [0, publish_dither_s); after `flips` measured flips one more hold, then
/// finished. Deterministic for a seed.
class FlipSequencer {
 public:
  explicit FlipSequencer(const LatencySettings& settings);
  /// The step for the next camera frame.
  SequencerStep on_frame();
  bool finished() const { return finished_; }
  int flips_measured() const { return measured_; }
  int flips_total() const { return settings_.flips; }

 private:
  int draw_hold();
  LatencySettings settings_;
  std::mt19937_64 rng_;
  Level level_ = Level::dark;
  bool started_ = false;
  bool finished_ = false;
  int frames_left_ = 0;  // frames until the next flip (or the end)
  int measured_ = 0;
};

/// The projector image of a level: mono8 of `size`, the region at the level's value, the rest dark.
cv::Mat render_level(Level level, cv::Size size, const LatencySettings& settings);

/// Mean grey of `region_px` ([x, y, w, h]; all 0 = whole frame) of a mono8, bgr8/rgb8 (mean of the
/// channels) or mono16 (scaled to 0-255) image. NaN when the region is empty after clipping.
double mean_grey(const cv::Mat& image, const std::vector<std::int64_t>& region_px);

/// Times every measured flip in `frames` and returns the latency (see LatencyResult). `flips` is in
/// publish order and starts with the first level (flips[0] is not measured). Never throws on data:
/// non-finite input is invalid_input; no flips or fewer than min_flips_used timed flips
/// insufficient_data; contrast below min_contrast_grey, inconsistent onsets (spread, flicker, an
/// onset before its publish) quality_gate; the detail names the rule.
LatencyResult estimate_latency(std::vector<CameraSample> frames, const std::vector<Flip>& flips,
                               const LatencySettings& settings);

/// The result as YAML the projection node reads (publish_to_photon_s, std_s, min_s, max_s,
/// flips_used, flips_seen, sub_frame, resolution_s, refresh_period_s, display_lag_s, outcome,
/// date), `date_utc` as given (ISO 8601).
std::string result_yaml(const LatencyResult& result, const std::string& date_utc);

}  // namespace mpar::latency_calibration
