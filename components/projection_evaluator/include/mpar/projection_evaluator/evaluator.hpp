// SPDX-License-Identifier: Apache-2.0
#pragma once
// The evaluator's core: tracking results in, per-frame projection errors and the accumulated
// table out. The node feeds it messages converted to these types and prints / publishes what
// it returns; everything measured is decided here.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>
#include <mpar/projection_evaluator/buckets.hpp>
#include <mpar/projection_evaluator/evaluation.hpp>
#include <mpar/projection_evaluator/frame_matcher.hpp>
#include <mpar/projection_evaluator/statistics.hpp>
#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>

namespace mpar::projection_evaluator {

/// What the evaluator compares and how it groups (the node fills it from its parameters:
/// evaluator_parameters(), and bucket_parameters() with the prefix "bucket_").
struct EvaluatorSettings {
  /// Tracking methods (topics) compared side by side; every sample names one of them.
  std::vector<std::string> methods{"pose/tracking"};
  TruthFrames truth_frames;
  BucketSettings buckets;
  std::size_t max_buffered_frames = 400;  ///< see FrameMatcher

  /// Throws std::invalid_argument listing every rule of evaluator_parameters() and of
  /// bucket_parameters() (as "bucket_<name>") broken, and the cross-field rules (at least one
  /// method, no method twice or empty, frame names not empty), after `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of EvaluatorSettings without its buckets (see bucket_parameters()).
const params::Table<EvaluatorSettings>& evaluator_parameters();

/// A point the content plans in `world`, and the model surface it lies on ("" = none, no
/// per-plane row).
struct PlannedPoint {
  Eigen::Vector3d position_world_m = Eigen::Vector3d::Zero();
  std::string surface;
};

/// The evaluation of one tracking result.
struct FrameResult {
  std::string method;
  std::int64_t stamp_ns = 0;
  std::string frame_id;
  /// ok: measured (points not empty). not_initialised: the tracker reported LOST, so there is no
  /// estimate to measure (counted as lost). insufficient_data: no planned point counts (none in
  /// the projector image, on the scene and visible). Otherwise points is empty, figures NaN.
  Outcome outcome;
  ViewBucket bucket;  ///< of the true projector
  /// The planned points that count: in the projector image, landed on the scene and visible
  /// from the true projector.
  std::vector<PointError> points;
  double median_m = 0.0;  ///< over `points`; NaN when empty
  double p95_m = 0.0;
};

/// Matches results to truth, measures each frame and accumulates the table; not thread-safe
/// (the node calls it under its mutex).
class Evaluator {
 public:
  /// Throws std::invalid_argument when settings.validate() does.
  Evaluator(EvaluatorSettings settings, sim_rig::RayCaster scene, std::vector<PlannedPoint> planned);

  /// The projector calibration the pipeline uses (K_given): results wait until it is known.
  void set_given_intrinsics(const render::PinholeIntrinsics& K_given);
  void add_true_projector_intrinsics(std::int64_t stamp_ns, const render::PinholeIntrinsics& K_projector_true);
  void add_true_transform(std::int64_t stamp_ns, const std::string& parent_frame, const std::string& child_frame,
                          const Eigen::Isometry3d& T_parent_child);
  /// Throws std::invalid_argument if sample.method is not one of settings.methods.
  void add_tracking(TrackingSample sample);
  /// Counts one projector frame: with content, or the fail-safe (dark) frame.
  void count_projector_frame(bool projecting);

  /// Evaluates every result whose ground truth (and K_given) is complete, adds it to the table
  /// and returns it, in arrival order.
  std::vector<FrameResult> evaluate_ready();

  std::uint64_t frames_evaluated(const std::string& method) const;
  std::uint64_t frames_lost(const std::string& method) const;
  const ErrorTable& table() const { return table_; }

  /// One status line (no line break): "[evaluator] t=<elapsed>s <last distance> <method>:
  /// N frames, L lost, median X mm ...".
  std::string status_line(double elapsed_s) const;
  /// The final report: the table, one summary line per method, the projector frame counts.
  std::string report() const;
  /// The table as CSV plus the rows "projector,frames,content|fail_safe,<count>,0,0,0".
  std::string csv() const;

 private:
  FrameResult evaluate(const MatchedFrame& frame);

  struct Counts {
    std::uint64_t frames = 0, lost = 0;
    double last_median_mm = 0.0;
  };
  EvaluatorSettings settings_;
  sim_rig::RayCaster scene_;
  std::vector<PlannedPoint> planned_;
  std::vector<Eigen::Vector3d> planned_world_m_;
  ViewBucketing bucketing_;
  FrameMatcher matcher_;
  std::optional<render::PinholeIntrinsics> K_given_;
  ErrorTable table_;
  std::map<std::string, Counts> counts_;  ///< every configured method, in name order
  std::string last_distance_label_;
  std::uint64_t frames_with_content_ = 0, frames_fail_safe_ = 0;
};

}  // namespace mpar::projection_evaluator
