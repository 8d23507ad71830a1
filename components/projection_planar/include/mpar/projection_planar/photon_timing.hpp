// SPDX-License-Identifier: Apache-2.0
#pragma once
// When a projector frame being made now will be on the wall (issue 15). The projection nodes
// predict the rig pose to that moment instead of drawing for the camera frame's exposure.
//
//   camera stamp (mid-exposure) --pipeline--> published --display latency--> first light
//   --frame interval--> replaced by the next frame
//
// The content is drawn for the middle of its interval on the wall: the eye averages the interval,
// so the middle is where the mean position error is smallest.

#include <cstddef>
#include <string>

#include <mpar/params/param_table.hpp>

namespace mpar::projection_planar {

/// Which pose the projector frame is drawn for.
enum class PredictionMode {
  off,       ///< the measured pose of the camera frame (standstill behaviour)
  vision,    ///< predicted to photon time from the vision poses alone
  odometry,  ///< vision fused with the robot's odometry (and IMU), predicted to photon time
};

/// The projection nodes' timing parameters (prefix "prediction."), read at start-up.
struct PhotonTimingSettings {
  PredictionMode mode = PredictionMode::off;
  /// YAML written by latency_calibration (key publish_to_photon_s); when set it overrides
  /// publish_to_photon_s. Relative: the share directory.
  std::string latency_file;
  /// Projector frame published -> its first light on the wall, s (measured by latency_calibration).
  double publish_to_photon_s = 0.0;
  /// Camera stamp -> projector frame published, at least, s. In a lock-step simulation now() is the
  /// step time, so the modelled stage delays are told here; in real time the node's own clock at
  /// publish counts (the larger wins).
  double min_pipeline_latency_s = 0.0;
  /// How long a frame stays on the wall, s; 0 = measured from the pose stamps (the camera rate).
  double frame_interval_s = 0.0;
  /// tf_static frames of the extrinsics the odometry needs (base -> camera).
  std::string base_frame = "base_link";
  std::string camera_frame = "camera_optical_frame";

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "prediction settings") const;
};

/// The parameter table of PhotonTimingSettings (without the "prediction." prefix).
const params::Table<PhotonTimingSettings>& photon_timing_parameters();

/// The photon time of a frame drawn now from the camera frame stamped `stamp_s`.
struct PhotonTime {
  double published_s = 0.0;  ///< expected publish time: max(now, stamp + min_pipeline_latency_s)
  double first_light_s = 0.0;
  double middle_s = 0.0;  ///< first light + half the frame interval: what the content is drawn for
};

/// `frame_interval_s` is the interval in force (settings or measured).
PhotonTime expected_photon_time(const PhotonTimingSettings& settings, double stamp_s, double now_s,
                                double frame_interval_s);

/// The frame interval from the stamps of successive poses: the median of the last `window`
/// positive differences (robust to a dropped frame). Until two stamps arrived: `fallback_s`.
class FrameIntervalEstimator {
 public:
  explicit FrameIntervalEstimator(double fallback_s = 1.0 / 30.0, std::size_t window = 15);
  void add(double stamp_s);
  double interval_s() const;
  void reset();

 private:
  double fallback_s_;
  std::size_t window_;
  double last_stamp_s_ = 0.0;
  bool have_last_ = false;
  std::size_t next_ = 0;
  double diffs_s_[64] = {};
  std::size_t count_ = 0;
};

/// Reads publish_to_photon_s from a latency_calibration YAML file. Throws std::runtime_error
/// naming the file and the rule (missing, unreadable, key absent, not finite or negative).
double load_publish_to_photon_s(const std::string& file);

}  // namespace mpar::projection_planar
