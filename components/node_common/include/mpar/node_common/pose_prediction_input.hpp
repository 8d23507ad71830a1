// SPDX-License-Identifier: Apache-2.0
#pragma once
// The node side of pose prediction (issue 15) that the projection generator nodes share: the
// "prediction.*" parameters, the robot's odometry and IMU in (odom, imu, tf_static base ->
// camera), the predictor, and the pose each projector frame is drawn for. The filter itself is
// the middleware-free pose_prediction core.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include <mpar/msgs/mpar_msgs/ProjectorFrameTiming.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/nav_msgs/Odometry.hpp>
#include <mpar/msgs/sensor_msgs/Imu.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/limited_log.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/pose_prediction/pose_predictor.hpp>
#include <mpar/projection_planar/fail_safe.hpp>
#include <mpar/projection_planar/photon_timing.hpp>
#include <mpar/runtime/node.hpp>

namespace mpar::node_common {

/// The pose a projector frame is drawn for, and what it was made for.
struct FramePose {
  projection_planar::PoseInput pose;  ///< the measured pose, or the prediction in its place
  projection_planar::PhotonTime photon;
  pose_prediction::PredictionSource source = pose_prediction::PredictionSource::none;
  double horizon_s = 0.0;
  double position_sigma_m = 0.0;
};

class PosePredictionInput {
 public:
  /// Declares the parameters "prediction.*" (photon timing and, unless mode is off, the
  /// predictor's) on `node` and, with mode odometry, subscribes odom, imu and tf_static. Every
  /// callback locks `mutex` (the projection node's frame lock). Throws on bad parameters or an
  /// unreadable latency file.
  PosePredictionInput(rt::Node& node, std::mutex& mutex);

  bool enabled() const { return settings_.mode != projection_planar::PredictionMode::off; }

  /// A tracker result (under the lock): a usable pose feeds the predictor, a lost one resets it.
  void on_pose(const mpar_msgs::msg::TrackingStatus& msg, const projection_planar::PoseInput& pose);

  /// The pose to draw the next frame with (under the lock): `measured` unchanged when prediction
  /// is off; else T_world_projector predicted to the frame's photon time, or the predictor's
  /// outcome (not usable: the fail-safe goes dark) in pose.outcome.
  FramePose frame_pose(const projection_planar::PoseInput& measured, double now_s);

  /// Fills the timing message of a frame drawn with `fp` (header and latencies are the node's).
  static void fill_timing(const FramePose& fp, mpar_msgs::msg::ProjectorFrameTiming& msg);

 private:
  void on_odometry(const nav_msgs::msg::Odometry& msg);
  void on_imu(const sensor_msgs::msg::Imu& msg);
  void on_tf_static(const tf2_msgs::msg::TFMessage& msg);

  rt::Node& node_;
  std::mutex& mutex_;
  SettingsParameters<projection_planar::PhotonTimingSettings> timing_parameters_;
  projection_planar::PhotonTimingSettings settings_;
  std::unique_ptr<SettingsParameters<pose_prediction::PredictorSettings>> predictor_parameters_;
  std::unique_ptr<pose_prediction::PosePredictor> predictor_;
  projection_planar::FrameIntervalEstimator interval_;
  Eigen::Isometry3d T_camera_projector_ = Eigen::Isometry3d::Identity();  // from the last tracker result
  bool have_base_camera_ = false;
  LimitedLog log_;
  std::shared_ptr<rt::Subscription<nav_msgs::msg::Odometry>> odom_sub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Imu>> imu_sub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_static_sub_;
};

}  // namespace mpar::node_common
