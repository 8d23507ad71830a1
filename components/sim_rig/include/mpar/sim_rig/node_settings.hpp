// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <mpar/params/param_table.hpp>
#include <mpar/sim_rig/timing.hpp>

namespace mpar::sim_rig {

/// How the sim steps: on its own clock, or when the pipeline answered the last frame.
enum class StepMode { realtime, lockstep };

/// The sim_rig node's parameters besides the renderer's (sim_rig_node_parameters() has the rules;
/// rate_hz, lockstep_timeout_s, max_steps and occlusion_intervals_s may change while it runs).
struct SimRigNodeSettings {
  std::string scene_file = "params/scene_planar_wall.yaml";  ///< relative: the share directory
  std::string rig_file = "params/sim_rig.yaml";              ///< relative: the share directory
  StepMode mode = StepMode::realtime;
  /// Steps per second of sim time (stamps are k / rate_hz in lock-step) and, in real time, of
  /// wall time.
  double rate_hz = 30.0;
  double lockstep_timeout_s = 0.5;  ///< lock-step: step anyway after waiting this long for an answer
  bool publish_depth = true;        ///< render the depth camera and publish camera/depth/points
  std::int64_t max_steps = 0;       ///< stop stepping after this many (0 = no limit)
  /// Hold the first step until camera/image_raw has this many subscriptions (0 = do not wait).
  std::int64_t wait_for_subscribers = 0;
  std::string world_frame = "world";
  std::string camera_frame = "camera_optical_frame";
  std::string depth_frame = "depth_optical_frame";
  std::string projector_frame = "projector_optical_frame";
  std::string ground_truth_suffix = "_gt";  ///< appended to the frames of the ground-truth tf
  /// Folder with camera.yaml, projector.yaml and camera_projector_extrinsics.yaml (what
  /// mpar_calibrate writes): the calibration the sim tells the pipeline (camera_info,
  /// projector/camera_info, tf_static camera -> projector) instead of the rig file's
  /// given_calibration. The sim still renders with the true one. Empty: the rig file's.
  std::string given_calibration_dir;
  /// [start, end, start, end, ...] sim-time intervals (s) in which the tags are covered.
  std::vector<double> occlusion_intervals_s;
  // Time model (issue 15); the defaults are the instantaneous camera and lock-step of before.
  double camera_exposure_s = 0.0;      ///< 0 = instantaneous; at most one frame period (1 / rate_hz)
  std::int64_t exposure_samples = 1;   ///< sub-frames averaged over the exposure (motion blur)
  double transfer_delay_s = 0.0;       ///< end of exposure -> camera/image_raw published
  double projector_refresh_hz = 60.0;  ///< projector frames are latched at k / projector_refresh_hz
  double display_lag_s = 0.0;          ///< latch -> light on the wall
  /// Lock-step only: modelled pipeline time from the camera frame's publish to the answer's publish.
  double processing_delay_s = 0.0;
  std::int64_t shown_samples = 5;        ///< true poses per ground_truth/projector/shown message
  std::string odom_frame = "odom";       ///< odom's header.frame_id
  std::string base_frame = "base_link";  ///< odom's child frame, imu's frame, tf_static parent of the camera

  CameraTiming camera_timing() const {
    return CameraTiming{camera_exposure_s, static_cast<int>(exposure_samples), transfer_delay_s};
  }
  ProjectorTiming projector_timing() const { return ProjectorTiming{projector_refresh_hz, display_lag_s}; }

  /// True if sim time `t_s` lies in one of the occlusion intervals ([start, end)).
  bool occluded(double t_s) const;
  /// Throws std::invalid_argument listing every violation (the table's, the interval rules and
  /// camera_exposure_s <= 1 / rate_hz), prefixed by `source`.
  void validate(const std::string& source = "sim_rig") const;
};

/// The parameter table of SimRigNodeSettings: the node's parameters, validate() and the README.
const params::Table<SimRigNodeSettings>& sim_rig_node_parameters();

/// Sim time of step `step` when the steps from `base_step` on are spaced 1 / rate_hz after
/// `base_time_s` (base 0, 0 without a rate change: exactly step / rate_hz).
double step_time_s(std::uint64_t step, std::uint64_t base_step, double base_time_s, double rate_hz);

}  // namespace mpar::sim_rig
