// SPDX-License-Identifier: Apache-2.0
#pragma once

// The calibration node: a thin adapter over CalibrationSession. camera/image_raw in, the answer
// image on projector/image stamped like the frame it answers (lock-step with the simulated rig),
// camera/camera_info and projector/camera_info for the coverage guidance and the projector size
// check. Progress goes to the log; the end of the run to the log and, with shutdown_when_done,
// the process exits.

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>

#include <mpar/calibration/calibration_session.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/runtime/node.hpp>

namespace mpar::calibration {

class CalibrationComponent : public rt::Node {
 public:
  explicit CalibrationComponent(const rt::NodeOptions& options);

  /// Asks for a capture (capture: on_request) or for the end of captures.
  void request_capture();
  void request_finish();
  /// Blocks until the run has ended or `timeout` passed; true when ended.
  bool wait_finished(std::chrono::milliseconds timeout);
  /// The run's end (valid once finished).
  SessionResult result() const;
  /// Camera frames received so far (mpar_calibrate warns when none arrive).
  std::uint64_t frames_received() const { return frames_received_.load(); }

 private:
  void on_image(const sensor_msgs::msg::Image& msg);
  void log(const std::vector<SessionMessage>& messages);
  void end_run();  // logs a failed end, wakes wait_finished, asks the process to exit

  node_common::SettingsParameters<CalibrationRunSettings> settings_;
  mutable std::mutex mutex_;  // the session: frames, camera_info and requests come on other threads
  std::condition_variable finished_cv_;
  std::unique_ptr<CalibrationSession> session_;
  bool finished_ = false;
  std::atomic<std::uint64_t> frames_received_{0};
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> projector_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> image_sub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> camera_info_sub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> projector_info_sub_;
};

}  // namespace mpar::calibration
