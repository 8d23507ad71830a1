// SPDX-License-Identifier: Apache-2.0
#pragma once
// Ground truth at photon time (issue 15): each projector frame that was on the wall is scored
// against the true projector motion over the interval it was shown, not against one pose at the
// camera stamp. The simulator reports the interval and the true pose samples over it
// (ShownFrame); the projection node reports the pose the frame was made for (FrameTiming); both
// carry the projector image's stamp, by which they are paired.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>
#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>

namespace mpar::projection_evaluator {

/// What the photon-time scoring groups and detects (the node declares it with the prefix "photon_").
struct PhotonSettings {
  /// Refresh rates whose physical minimum smear (the sweep of the content in 1/rate at the true
  /// motion) is reported; the table has one column per rate.
  std::vector<double> refresh_rates_hz{60.0, 120.0, 240.0};
  /// The rig counts as stopped when both its speed and its angular rate over a shown frame are at
  /// most these; a moving frame followed by a stopped one is a stop.
  double stopped_speed_mps = 0.002;
  double stopped_rate_dps = 0.2;
  double overshoot_window_s = 0.5;  ///< after a stop, the largest frame median error in this window is the overshoot
  std::int64_t max_buffered_frames = 200;  ///< see PhotonMatcher

  /// Every rule of photon_parameters() broken (each name after `prefix`) and the cross-field
  /// rule (at least one refresh rate).
  std::vector<std::string> violations(const std::string& prefix = "") const;
  /// Throws std::invalid_argument listing every violation, after `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of PhotonSettings.
const params::Table<PhotonSettings>& photon_parameters();

/// Where the pose a projector frame was made for came from (the values of
/// mpar_msgs/ProjectorFrameTiming's SOURCE_* constants).
enum class PredictionSource : std::uint8_t { none = 0, vision = 1, odometry = 2 };
/// "none", "vision", "odometry".
const char* source_name(PredictionSource s);

/// The simulator's truth of one projector frame on the wall.
struct ShownFrame {
  std::int64_t stamp_ns = 0;   ///< the projector image's stamp: the key to its FrameTiming
  double shown_from_s = 0.0;   ///< first refresh it is on the wall
  double shown_until_s = 0.0;  ///< when the next frame replaced it
  std::string phase;           ///< the trajectory's phase at shown_from_s ("" = none)
  /// Increasing times spanning [shown_from_s, shown_until_s], and the true T_world_projector at each.
  std::vector<double> sample_times_s;
  std::vector<Eigen::Isometry3d> T_world_projector_true;
  render::PinholeIntrinsics K_true;  ///< true projector intrinsics in effect over the interval
};

/// What the projection node made one projector frame for.
struct FrameTiming {
  std::int64_t stamp_ns = 0;
  bool content = true;  ///< false: a fail-safe (dark) frame, counted apart
  double photon_time_s = 0.0;
  Eigen::Isometry3d T_world_projector_used = Eigen::Isometry3d::Identity();
  PredictionSource source = PredictionSource::none;
  double prediction_horizon_s = 0.0;
};

/// A shown frame with the timing of the same stamp.
struct PhotonMatch {
  ShownFrame shown;
  FrameTiming timing;
};

/// Pairs ShownFrame and FrameTiming by stamp, in either arrival order. Not thread-safe.
class PhotonMatcher {
 public:
  /// `max_buffered` bounds the unpaired entries of each side: beyond it the oldest stamp is
  /// dropped (a frame replaced before it reached the wall never gets a ShownFrame).
  explicit PhotonMatcher(std::size_t max_buffered = 200);
  /// A second entry of a stamp already waiting replaces the first.
  void add_shown(ShownFrame shown);
  void add_timing(FrameTiming timing);
  /// Removes and returns every pair complete now, in stamp order.
  std::vector<PhotonMatch> take_ready();
  std::size_t waiting_shown() const { return shown_.size(); }
  std::size_t waiting_timing() const { return timing_.size(); }
  std::uint64_t dropped() const { return dropped_; }  ///< entries dropped unpaired by the bound

 private:
  void prune();
  std::size_t max_buffered_;
  std::map<std::int64_t, ShownFrame> shown_;
  std::map<std::int64_t, FrameTiming> timing_;
  std::uint64_t dropped_ = 0;
};

/// One planned point of one shown frame.
struct PhotonPointError {
  Eigen::Vector3d planned_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_landed_world_m = Eigen::Vector3d::Zero();  ///< mean over the samples of where it is lit
  double error_m = 0.0;                                           ///< |mean landed - planned|: what the eye averages
  double smear_m = 0.0;                                           ///< path length of the lit point over the interval
};

/// The score of one shown frame.
struct PhotonFrameResult {
  std::int64_t stamp_ns = 0;
  double shown_from_s = 0.0;
  double shown_until_s = 0.0;
  std::string phase;
  bool content = false;
  PredictionSource source = PredictionSource::none;
  double prediction_horizon_s = 0.0;
  double speed_mps = 0.0;         ///< path length of the true projector position over the samples / their span
  double angular_rate_dps = 0.0;  ///< summed rotation angle between samples / their span
  /// ok: measured (points not empty). insufficient_data: a dark frame (content false), or no
  /// planned point drawn inside the projector image, lit on the scene and visible at every
  /// sample. invalid_input: fewer than two samples, times and poses of different count, times
  /// not increasing. Figures NaN unless ok (speed and rate are set whenever the samples are valid).
  Outcome outcome;
  std::vector<PhotonPointError> points;  ///< the counted points
  double median_m = 0.0;                 ///< of the points' error_m
  double p95_m = 0.0;
  double smear_median_m = 0.0;
  /// Per PhotonSettings::refresh_rates_hz: median over the points of smear / span / rate.
  std::vector<double> min_smear_m;
};

/// Scores one pair: each planned point is drawn at u = project(K_given, T_used^-1 X); at sample i
/// the true projector (pose i, K_true) lights u at L_i (ray cast onto `scene`). A point counts when
/// u is in the projector image and every L_i exists and sees X unobstructed.
PhotonFrameResult evaluate_shown_frame(const sim_rig::RayCaster& scene, const render::PinholeIntrinsics& K_given,
                                       const std::vector<Eigen::Vector3d>& planned_world_m, const PhotonMatch& match,
                                       const std::vector<double>& refresh_rates_hz);

/// One row of the photon table: a phase, or "all".
struct PhotonRow {
  std::string phase;
  std::uint64_t frames = 0;           ///< shown frames scored (dark ones included)
  std::uint64_t content_frames = 0;   ///< of them with content
  std::uint64_t measured_frames = 0;  ///< content frames with at least one counted point
  std::size_t points = 0;
  double median_m = 0.0;  ///< over every counted point of the phase; NaN when none
  double p95_m = 0.0;
  double smear_median_m = 0.0;      ///< median of the frames' smear medians
  std::vector<double> min_smear_m;  ///< median of the frames' min smear, per refresh rate
  double speed_median_mps = 0.0;    ///< of the measured frames
  double horizon_median_s = 0.0;    ///< of the content frames
  std::string source;               ///< the most frequent source of the content frames ("" if none)
  std::uint64_t stops = 0;          ///< moving -> stopped transitions in the phase
  double overshoot_m = 0.0;         ///< max frame median within overshoot_window_s after each stop; NaN when no stop
};

/// Scores pairs and accumulates the photon table; not thread-safe (the node calls it under its mutex).
class PhotonEvaluator {
 public:
  /// Throws std::invalid_argument when settings.validate() does.
  PhotonEvaluator(PhotonSettings settings, sim_rig::RayCaster scene, std::vector<Eigen::Vector3d> planned_world_m);

  /// The projector calibration the pipeline draws with: pairs wait until it is known.
  void set_given_intrinsics(const render::PinholeIntrinsics& K_given);
  void add_shown(ShownFrame shown) { matcher_.add_shown(std::move(shown)); }
  void add_timing(FrameTiming timing) { matcher_.add_timing(std::move(timing)); }

  /// Scores every pair complete now, adds it to the table and returns it, in stamp order.
  std::vector<PhotonFrameResult> evaluate_ready();

  std::uint64_t frames_scored() const { return records_.size(); }
  const PhotonMatcher& matcher() const { return matcher_; }
  /// The table: one row per phase in order of first shown frame, then "all" (only when some frame was scored).
  std::vector<PhotonRow> rows() const;
  /// The printed table with a title line; "" when no frame was scored.
  std::string report() const;
  /// One row per scored frame, in shown order: header
  /// "stamp_s,phase,content,speed_mps,angular_rate_dps,source,horizon_ms,median_mm,p95_mm,smear_mm".
  std::string frames_csv() const;

 private:
  /// A scored frame without its points (a long run keeps thousands), with their errors.
  struct Record {
    PhotonFrameResult result;
    std::vector<double> errors_m;
  };
  PhotonRow row_of(const std::string& phase, const std::vector<const Record*>& frames) const;

  PhotonSettings settings_;
  sim_rig::RayCaster scene_;
  std::vector<Eigen::Vector3d> planned_world_m_;
  PhotonMatcher matcher_;
  std::optional<render::PinholeIntrinsics> K_given_;
  std::vector<Record> records_;  ///< every scored frame, in scoring order (the table is computed from them)
};

}  // namespace mpar::projection_evaluator
