// SPDX-License-Identifier: Apache-2.0
#pragma once
// The DDS side every projection generator node shares (planar warp, rendered model): the
// fail-safe's parameters, the projector's calibration (latched camera_info or a file),
// pose/tracking in, projector/image and projection/status out, and the watchdog that darkens a
// stale projection. Nodes only; the generator cores stay middleware-free.

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

#include <mpar/msgs/builtin_interfaces/Time.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionStatus.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorFrameTiming.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/node_common/pose_prediction_input.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/projection_planar/fail_safe.hpp>
#include <mpar/projection_planar/node_settings.hpp>
#include <mpar/runtime/node.hpp>

namespace mpar::node_common {

class ProjectionNode : public rt::Node {
 public:
  /// Declares the parameters of projection_planar::generator_node_parameters() (projector
  /// calibration file, frame, watchdog rate; read-only) and fail_safe_parameters() (all live);
  /// throws on bad values.
  explicit ProjectionNode(const rt::NodeOptions& options);

 protected:
  /// Derived constructors call this last: from then on fail-safe changes are applied; it starts
  /// the generator from projector_info_file if given, then subscribes and publishes.
  void start_io();
  /// Builds the generator for the projector (under the lock): at start and again whenever
  /// projector/camera_info brings another calibration of the same resolution. May throw.
  virtual void configure(const planar_pose::CameraInfo& projector) = 0;
  virtual bool configured() const = 0;
  /// Projector frame for `pose` at `now_s` into `frame` (projector size, bgr8), under the lock;
  /// returns the generator's outcome (usable = content shown).
  virtual Outcome render(const projection_planar::PoseInput& pose, double now_s, cv::Mat& frame) = 0;
  /// Hands accepted fail-safe settings to the generator, if configured (under the lock). An
  /// exception refuses the change.
  virtual void update_fail_safe(const projection_planar::FailSafeSettings& settings) = 0;

  /// The lock every frame and every virtual above is called under (the subscriptions' and the
  /// watchdog's threads, and parameter changes).
  std::mutex& frame_mutex() { return mutex_; }

  /// The fail-safe settings in force; under the lock once start_io has run.
  projection_planar::FailSafeSettings fail_safe_;

 private:
  void start(const planar_pose::CameraInfo& projector);
  void publish_frame();

  SettingsParameters<projection_planar::GeneratorNodeSettings> node_settings_;
  SettingsParameters<projection_planar::FailSafeSettings> fail_safe_settings_;
  std::string projector_file_;
  std::string projector_frame_;
  double watchdog_hz_ = 30.0;
  int width_ = 0, height_ = 0;
  std::optional<planar_pose::CameraInfo> projector_;  // the calibration in use
  std::mutex mutex_;
  std::unique_ptr<PosePredictionInput> prediction_;  // the pose each frame is drawn for (issue 15)
  projection_planar::PoseInput pose_;
  double pose_received_s_ = 0.0;  // now() when pose_ arrived
  builtin_interfaces::msg::Time last_stamp_;
  bool showing_content_ = false;
  std::string last_reason_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> image_pub_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectionStatus>> status_pub_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::ProjectorFrameTiming>> timing_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> info_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>> pose_sub_;
  std::shared_ptr<rt::Timer> watchdog_;
};

}  // namespace mpar::node_common
