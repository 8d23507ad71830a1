// SPDX-License-Identifier: Apache-2.0
#pragma once
// Pairs each tracking result with the simulator's ground truth of the same stamp. Results and
// the parts of the truth (true intrinsics, true projector and camera poses) arrive on separate
// topics, in any order; a result waits until its truth is complete.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <mpar/renderer/camera_model.hpp>

namespace mpar::projection_evaluator {

/// The frame names the ground-truth transforms are recognised by.
struct TruthFrames {
  std::string world_frame = "world";
  std::string projector_frame = "projector_optical_frame_gt";  ///< T_world_projector of the true projector
  std::string camera_frame = "camera_optical_frame_gt";        ///< T_world_camera of the true camera
};

/// Ground truth of one simulator step; complete when every part has arrived.
struct GroundTruth {
  std::optional<render::PinholeIntrinsics> K_projector_true;
  std::optional<Eigen::Isometry3d> T_world_projector_true;
  std::optional<Eigen::Isometry3d> T_world_camera_true;
  bool complete() const { return K_projector_true && T_world_projector_true && T_world_camera_true; }
};

/// One tracking result of one method (its tracking topic).
struct TrackingSample {
  std::string method;         ///< the tracking topic it came on, e.g. "pose/tracking"
  std::int64_t stamp_ns = 0;  ///< the camera frame's stamp: the key to the ground truth
  std::string frame_id;       ///< the result's header frame, passed through to the evaluation
  bool lost = false;          ///< the tracker's state was LOST: counted, not measured
  Eigen::Isometry3d T_world_projector_estimated = Eigen::Isometry3d::Identity();
};

/// A tracking result with the complete ground truth of its stamp.
struct MatchedFrame {
  TrackingSample sample;
  GroundTruth truth;
};

/// Holds truth per stamp and results waiting for it.
class FrameMatcher {
 public:
  /// `max_buffered` bounds both the stamps of truth kept and the results waiting: beyond it
  /// the oldest stamp's truth and the earliest-arrived result are dropped.
  explicit FrameMatcher(TruthFrames frames = {}, std::size_t max_buffered = 400);

  void add_projector_intrinsics(std::int64_t stamp_ns, const render::PinholeIntrinsics& K_projector_true);
  /// A transform `T_parent_child` from the ground-truth tf; ignored unless parent is the world
  /// frame and child is the true projector or camera frame.
  void add_transform(std::int64_t stamp_ns, const std::string& parent_frame, const std::string& child_frame,
                     const Eigen::Isometry3d& T_parent_child);
  void add_tracking(TrackingSample sample);

  /// Removes and returns, in arrival order, every waiting result whose truth is complete; then
  /// applies the buffer bound. Truth stays (several methods share a stamp).
  std::vector<MatchedFrame> take_ready();
  /// Applies the buffer bound without matching (used while something else is still missing).
  void prune();

  std::size_t waiting() const { return pending_.size(); }
  std::size_t truth_stamps() const { return truth_.size(); }

 private:
  TruthFrames frames_;
  std::size_t max_buffered_;
  std::map<std::int64_t, GroundTruth> truth_;
  std::vector<TrackingSample> pending_;
};

}  // namespace mpar::projection_evaluator
