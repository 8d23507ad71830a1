// SPDX-License-Identifier: Apache-2.0
#include "latency_calibration_component.hpp"

#include <cmath>
#include <ctime>

#include <mpar/calibration/calibration_files.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

namespace mpar::latency_calibration {

LatencyCalibrationComponent::LatencyCalibrationComponent(const rt::NodeOptions& options)
    : rt::Node(options), settings_(*this, latency_parameters()), s_(settings_.current()), sequencer_(s_) {
  projector_pub_ = create_publisher<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(2));
  projector_info_sub_ = create_subscription<sensor_msgs::msg::CameraInfo>(
      "projector/camera_info", rt::QoS::transient_local(),
      [this](const std::shared_ptr<const sensor_msgs::msg::CameraInfo>& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        projector_size_ = cv::Size(static_cast<int>(m->width()), static_cast<int>(m->height()));
      });
  image_sub_ = create_subscription<sensor_msgs::msg::Image>(
      "camera/image_raw", rt::QoS::sensor_data(),
      [this](const std::shared_ptr<const sensor_msgs::msg::Image>& msg) { on_image(*msg); });
  publisher_ = std::thread([this] { publisher_loop(); });
  logger().info("latency calibration: %d flips, hold %d-%d frames, dither %.1f ms, exposure %.1f ms%s", s_.flips,
                s_.hold_frames_min, s_.hold_frames_max, s_.publish_dither_s * 1e3, s_.camera_exposure_s * 1e3,
                s_.camera_exposure_s > 0.0 ? "" : " (unknown: frame-period resolution)");
}

LatencyCalibrationComponent::~LatencyCalibrationComponent() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (publisher_.joinable()) publisher_.join();
}

void LatencyCalibrationComponent::on_image(const sensor_msgs::msg::Image& msg) {
  double grey = std::nan("");
  try {
    grey = mean_grey(conv::view(msg), s_.camera_region_px);
  } catch (const conv::ImageError& e) {
    logger().error("camera/image_raw frame skipped: %s", e.what());
    return;
  }
  const double stamp_s = rt::Time::from_msg(msg.header().stamp()).seconds();
  bool end = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (finished_) return;
    if (projector_size_.area() <= 0) {
      if (!warned_no_projector_info_) {
        logger().warn("camera frames before projector/camera_info are not answered (the projector size is unknown)");
        warned_no_projector_info_ = true;
      }
      return;
    }
    if (!std::isfinite(grey)) {
      logger().warn("camera frame: camera_region_px is outside the %ux%u frame", msg.width(), msg.height());
      return;
    }
    frames_.push_back(CameraSample{stamp_s, s_.camera_exposure_s, grey});
    const SequencerStep step = sequencer_.on_frame();
    if (step.finished) {
      finished_ = true;
      end = true;
    }
    Pending p;
    p.flip = step.flip;
    p.measured = step.measured;
    p.level = step.level;
    p.due = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                   std::chrono::duration<double>(step.publish_delay_s));
    // In order: an answer never overtakes a delayed flip before it.
    if (!queue_.empty() && queue_.back().due > p.due) p.due = queue_.back().due;
    const cv::Mat grey_image = render_level(step.level, projector_size_, s_);
    cv::Mat bgr;
    cv::merge(std::vector<cv::Mat>{grey_image, grey_image, grey_image}, bgr);
    p.image = conv::to_image_msg(bgr, "bgr8");
    p.image->header().stamp(msg.header().stamp());
    p.image->header().frame_id("projector_optical_frame");
    queue_.push_back(std::move(p));
  }
  cv_.notify_all();
  if (end) finish();
}

void LatencyCalibrationComponent::publisher_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    const auto due = queue_.front().due;
    if (cv_.wait_until(lock, due, [this] { return stopping_; })) return;
    Pending p = std::move(queue_.front());
    queue_.pop_front();
    // The publish instant is what the estimator times from: taken right at the publish.
    const double published_s = now().seconds();
    if (p.flip) {
      flips_.push_back(Flip{published_s, p.level});
      if (p.measured) {
        logger().info("flip %zu/%d to %s at %.4f s", flips_.size() - 1, s_.flips,
                      p.level == Level::bright ? "bright" : "dark", published_s);
      }
    }
    lock.unlock();
    projector_pub_->publish(std::move(p.image));
    lock.lock();
    cv_.notify_all();
  }
}

void LatencyCalibrationComponent::finish() {
  std::vector<CameraSample> frames;
  std::vector<Flip> flips;
  {
    // Every queued flip is published before the estimate (its publish time is needed).
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return stopping_ || queue_.empty(); });
    frames = frames_;
    flips = flips_;
  }
  const LatencyResult r = estimate_latency(frames, flips, s_);
  if (r.outcome.usable()) {
    logger().info(
        "publish -> photon %.2f ms (std %.2f, min %.2f, max %.2f ms), %d flips used of %d seen / %d; %s resolution "
        "%.2f ms; refresh %.3f ms, display lag %.2f ms%s%s; dark %.1f bright %.1f grey",
        r.publish_to_photon_s * 1e3, r.std_s * 1e3, r.min_s * 1e3, r.max_s * 1e3, r.flips_used, r.flips_seen,
        r.flips_published, r.sub_frame ? "sub-frame" : "frame-period", r.resolution_s * 1e3, r.refresh_period_s * 1e3,
        r.display_lag_s * 1e3, r.refresh_note.empty() ? "" : ": ", r.refresh_note.c_str(), r.dark_grey, r.bright_grey);
    if (!r.outcome.ok()) logger().warn("%s", r.outcome.to_string().c_str());
  } else {
    logger().error("latency calibration failed: %s", r.outcome.to_string().c_str());
  }
  if (!s_.output_file.empty()) {
    char date[32];
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm);
    const Outcome written = calibration::write_file_atomically(s_.output_file, result_yaml(r, date));
    if (written.ok()) {
      logger().info("result written to %s", s_.output_file.c_str());
    } else {
      logger().error("result not written: %s", written.to_string().c_str());
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    result_ = r;
    stopping_ = true;
  }
  cv_.notify_all();
  if (s_.shutdown_when_done) rt::request_shutdown();
}

bool LatencyCalibrationComponent::wait_finished(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [this] { return finished_ && stopping_; });
}

LatencyResult LatencyCalibrationComponent::result() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return result_;
}

}  // namespace mpar::latency_calibration

MPAR_REGISTER_COMPONENT(mpar::latency_calibration::LatencyCalibrationComponent)
