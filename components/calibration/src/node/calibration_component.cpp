// SPDX-License-Identifier: Apache-2.0
#include "calibration_component.hpp"

#include <mpar/conversions/image.hpp>
#include <mpar/node_common/camera_info_msg.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <opencv2/imgproc.hpp>

namespace mpar::calibration {

CalibrationComponent::CalibrationComponent(const rt::NodeOptions& options)
    : rt::Node(options), settings_(*this, calibration_run_parameters()) {
  session_ = std::make_unique<CalibrationSession>(settings_.current(), rt::share_dir());
  projector_pub_ = create_publisher<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(2));
  image_sub_ = create_subscription<sensor_msgs::msg::Image>(
      "camera/image_raw", rt::QoS::sensor_data(),
      [this](const std::shared_ptr<const sensor_msgs::msg::Image>& msg) { on_image(*msg); });
  camera_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
      "camera/camera_info", rt::QoS().keep_last(1),
      [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        session_->set_camera_guess(node_common::from_camera_info_msg(*m));
      });
  projector_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
      "projector/camera_info", rt::QoS::transient_local(),
      [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
        bool ended = false;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          const bool was = session_->finished();
          session_->set_projector_size(static_cast<int>(m->width()), static_cast<int>(m->height()));
          ended = !was && session_->finished();
          if (ended) finished_ = true;
        }
        if (ended) end_run();
      });
  const auto& s = session_->settings();
  logger().info("%s with the %s board; %zu patterns of %dx%d px; files in %s",
                s.mode == RunMode::check ? "checking the calibration" : "calibrating",
                s.board == BoardKind::tag_map ? s.tag_map_file.c_str() : "checkerboard",
                session_->projector_images().size(), s.gray_code.width_px, s.gray_code.height_px,
                s.calibration_dir.c_str());
}

void CalibrationComponent::log(const std::vector<SessionMessage>& messages) {
  for (const auto& m : messages) {
    switch (m.level) {
      case SessionMessage::Level::info: logger().info("%s", m.text.c_str()); break;
      case SessionMessage::Level::warn: logger().warn("%s", m.text.c_str()); break;
      case SessionMessage::Level::error: logger().error("%s", m.text.c_str()); break;
    }
  }
}

void CalibrationComponent::on_image(const sensor_msgs::msg::Image& msg) {
  ++frames_received_;
  FrameStep step;
  cv::Mat answer;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) return;
    try {
      const cv::Mat image = conv::view(msg);
      step = session_->on_frame(rt::Time::from_msg(msg.header().stamp()).ns, image, msg.encoding());
    } catch (const conv::ImageError& e) {
      logger().error("camera/image_raw frame skipped: %s", e.what());
      return;
    } catch (const std::exception& e) {  // the callback boundary: a library failure ends nothing silently
      logger().error("calibration step failed: %s", e.what());
      return;
    }
    if (step.show_image >= 0) answer = session_->projector_images()[static_cast<std::size_t>(step.show_image)];
  }
  log(step.messages);
  if (!answer.empty()) {
    cv::Mat bgr;
    cv::cvtColor(answer, bgr, cv::COLOR_GRAY2BGR);
    auto out = conv::to_image_msg(bgr, "bgr8");
    out->header().stamp(msg.header().stamp());
    out->header().frame_id("projector_optical_frame");
    projector_pub_->publish(std::move(out));
  }
  if (step.finished) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
    }
    end_run();
  }
}

void CalibrationComponent::end_run() {
  const SessionResult r = result();
  if (!r.outcome.usable()) logger().error("calibration run ended: %s", r.outcome.to_string().c_str());
  finished_cv_.notify_all();
  if (session_->settings().shutdown_when_done) rt::request_shutdown();
}

void CalibrationComponent::request_capture() {
  std::lock_guard<std::mutex> lock(mutex_);
  session_->request_capture();
}

void CalibrationComponent::request_finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  session_->request_finish();
}

bool CalibrationComponent::wait_finished(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return finished_cv_.wait_for(lock, timeout, [this] { return finished_; });
}

SessionResult CalibrationComponent::result() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return session_->result();
}

}  // namespace mpar::calibration

MPAR_REGISTER_COMPONENT(mpar::calibration::CalibrationComponent)
