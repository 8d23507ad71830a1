// SPDX-License-Identifier: Apache-2.0
#pragma once

// The latency calibration node: camera/image_raw in, one projector/image per camera frame out (the
// level the FlipSequencer chooses, stamped like the frame, so it steps the simulator in lock-step),
// flips published after the sequencer's dither on a publisher thread; when the run ends the
// estimate is logged and written as YAML. The publish time of a flip is this node's clock at the
// publish: use_sim_time with the simulator, so that it is the clock of the camera stamps.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <mpar/latency_calibration/latency_calibration.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/runtime/node.hpp>

namespace mpar::latency_calibration {

/// The node `latency_calibration`: see the component README.
class LatencyCalibrationComponent : public rt::Node {
 public:
  explicit LatencyCalibrationComponent(const rt::NodeOptions& options);
  ~LatencyCalibrationComponent() override;

  /// Blocks until the run has ended or `timeout` passed; true when ended.
  bool wait_finished(std::chrono::milliseconds timeout);
  /// The run's result (valid once finished).
  LatencyResult result() const;

 private:
  struct Pending {
    std::chrono::steady_clock::time_point due;
    std::unique_ptr<sensor_msgs::msg::Image> image;
    bool flip = false;
    bool measured = false;
    Level level = Level::dark;
  };

  void on_image(const sensor_msgs::msg::Image& msg);
  void publisher_loop();
  void finish();

  node_common::SettingsParameters<LatencySettings> settings_;
  LatencySettings s_;  // the settings of this run (none is live)
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  FlipSequencer sequencer_;
  cv::Size projector_size_;
  std::vector<CameraSample> frames_;
  std::vector<Flip> flips_;
  std::deque<Pending> queue_;
  bool finished_ = false;
  bool stopping_ = false;
  bool warned_no_projector_info_ = false;
  LatencyResult result_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> projector_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> image_sub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::CameraInfo>> projector_info_sub_;
  std::thread publisher_;
};

}  // namespace mpar::latency_calibration
