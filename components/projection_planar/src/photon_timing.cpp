// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_planar/photon_timing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace mpar::projection_planar {

const params::Table<PhotonTimingSettings>& photon_timing_parameters() {
  using S = PhotonTimingSettings;
  static const params::Table<S> table = {
      params::choice(
          "mode", &S::mode,
          {{"off", PredictionMode::off}, {"vision", PredictionMode::vision}, {"odometry", PredictionMode::odometry}},
          "off: draw for the camera frame's pose; vision: predict to photon time from the vision poses; "
          "odometry: fuse odom/imu and predict to photon time"),
      params::field("latency_file", &S::latency_file, "",
                    "latency_calibration YAML (publish_to_photon_s); overrides publish_to_photon_s when set"),
      params::field("publish_to_photon_s", &S::publish_to_photon_s, "s",
                    "projector frame published -> first light on the wall (measured by latency_calibration)")
          .range(0.0, 1.0),
      params::field("min_pipeline_latency_s", &S::min_pipeline_latency_s, "s",
                    "camera stamp -> projector frame published, at least (lock-step sims: the modelled stage delays)")
          .range(0.0, 1.0),
      params::field("frame_interval_s", &S::frame_interval_s, "s",
                    "how long a frame stays on the wall; 0 = measured from the pose stamps")
          .range(0.0, 1.0),
      params::field("base_frame", &S::base_frame, "", "robot base frame of the odometry (tf_static base -> camera)"),
      params::field("camera_frame", &S::camera_frame, "", "camera optical frame (tf_static base -> camera)"),
  };
  return table;
}

void PhotonTimingSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(photon_timing_parameters(), *this);
  if (mode == PredictionMode::odometry && (base_frame.empty() || camera_frame.empty()))
    errors.push_back("mode = odometry: base_frame and camera_frame must name the tf_static frames");
  params::throw_if_any(source, errors);
}

PhotonTime expected_photon_time(const PhotonTimingSettings& s, double stamp_s, double now_s, double frame_interval_s) {
  PhotonTime t;
  t.published_s = std::max(now_s, stamp_s + s.min_pipeline_latency_s);
  t.first_light_s = t.published_s + s.publish_to_photon_s;
  t.middle_s = t.first_light_s + 0.5 * frame_interval_s;
  return t;
}

FrameIntervalEstimator::FrameIntervalEstimator(double fallback_s, std::size_t window)
    : fallback_s_(fallback_s), window_(std::clamp<std::size_t>(window, 1, 64)) {}

void FrameIntervalEstimator::add(double stamp_s) {
  if (!std::isfinite(stamp_s)) return;
  if (have_last_ && stamp_s > last_stamp_s_) {
    diffs_s_[next_] = stamp_s - last_stamp_s_;
    next_ = (next_ + 1) % window_;
    count_ = std::min(count_ + 1, window_);
  }
  if (!have_last_ || stamp_s > last_stamp_s_) last_stamp_s_ = stamp_s;
  have_last_ = true;
}

double FrameIntervalEstimator::interval_s() const {
  if (count_ == 0) return fallback_s_;
  std::vector<double> d(diffs_s_, diffs_s_ + count_);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

void FrameIntervalEstimator::reset() {
  have_last_ = false;
  count_ = 0;
  next_ = 0;
}

double load_publish_to_photon_s(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const std::exception& e) {
    throw std::runtime_error("latency file " + file + ": cannot be read: " + e.what());
  }
  const YAML::Node v = root["publish_to_photon_s"];
  if (!v || !v.IsScalar()) throw std::runtime_error("latency file " + file + ": no key publish_to_photon_s");
  double s = 0.0;
  try {
    s = v.as<double>();
  } catch (const std::exception&) {
    throw std::runtime_error("latency file " + file + ": publish_to_photon_s = '" + v.Scalar() + "' is not a number");
  }
  if (!std::isfinite(s) || s < 0.0 || s > 1.0)
    throw std::runtime_error("latency file " + file + ": publish_to_photon_s = " + v.Scalar() +
                             " must be finite and in [0, 1] s");
  return s;
}

}  // namespace mpar::projection_planar
