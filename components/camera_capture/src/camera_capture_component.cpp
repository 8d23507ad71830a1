// SPDX-License-Identifier: Apache-2.0
// camera_capture component: frames from a V4L2 camera, a video file or an image sequence, published
// on camera/image_raw with the camera's calibration on camera/camera_info (same stamp), like the
// simulated rig does. Capture runs on a thread of its own because device reads block.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include <mpar/camera_capture/frame_source.hpp>
#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/node_common/camera_info_msg.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/planar_pose/camera_info.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::camera_capture {

namespace {

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

class CameraCaptureComponent : public rt::Node {
 public:
  explicit CameraCaptureComponent(const rt::NodeOptions& options)
      : rt::Node(options), settings_(*this, capture_parameters()), node_settings_(*this, capture_node_parameters()) {
    CaptureSettings s = settings_.current();
    const std::string where = "node '" + fully_qualified_name() + "'";
    if (s.source == "images" || s.source == "video") s.path = rt::resolve_share_path(s.path);

    const std::string info_file = rt::resolve_share_path(s.camera_info_file);
    const planar_pose::CameraInfo calibration = planar_pose::load_camera_info(info_file);
    if (s.width_px > 0 && (s.width_px != calibration.width_px || s.height_px != calibration.height_px)) {
      throw std::runtime_error(where + ": requested resolution " + size_text(s.width_px, s.height_px) +
                               " differs from camera_info_file " + info_file + " (" +
                               size_text(calibration.width_px, calibration.height_px) + ")");
    }
    source_ = make_frame_source(s, cv::Size(calibration.width_px, calibration.height_px));
    const cv::Size size = source_->frame_size();
    if (size.width != calibration.width_px || size.height != calibration.height_px) {
      throw std::runtime_error(where + ": " + source_->description() + " gives " + size_text(size.width, size.height) +
                               " frames but camera_info_file " + info_file + " is for " +
                               size_text(calibration.width_px, calibration.height_px));
    }
    camera_info_ = node_common::to_camera_info_msg(calibration, s.frame_id);
    frame_id_ = s.frame_id;
    // A device paces itself; file sources are paced here at rate_hz, which may change live.
    paced_ = s.source != "v4l2";
    rate_hz_ = s.rate_hz;
    report_period_s_.store(node_settings_.current().report_period_s);
    settings_.on_change([this](const CaptureSettings& c) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        rate_hz_ = c.rate_hz;
        rate_changed_ = true;
      }
      wake_.notify_all();  // a capture thread waiting for the old period re-plans at once
    });
    node_settings_.on_change([this](const CaptureNodeSettings& n) { report_period_s_.store(n.report_period_s); });

    // Reliable writers reach both reliable and best-effort (sensor data) readers.
    image_pub_ = create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(5));
    info_pub_ = create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", rt::QoS().keep_last(5));
    logger().info("%s, calibration %s, frame %s", source_->description().c_str(), info_file.c_str(), frame_id_.c_str());
    // Last: the thread uses everything above.
    thread_ = std::thread([this] { run(); });
  }

  ~CameraCaptureComponent() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    // A device read in progress returns with the next frame (or the driver's timeout).
    if (thread_.joinable()) thread_.join();
  }

 private:
  using Clock = std::chrono::steady_clock;

  static Clock::duration period_of(double rate_hz) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  }

  // Waits until the next frame is due (a file source at rate_hz; at once if unpaced or for a
  // device) and returns the rate it was paced at (0: unpaced); nullopt on stop. `due` is the
  // schedule, `last` when the previous frame was read: a new rate counts from that frame.
  std::optional<double> wait_for_next(Clock::time_point& due, Clock::time_point last) {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (stop_) return std::nullopt;
      if (rate_changed_) {
        rate_changed_ = false;
        due = rate_hz_ > 0.0 ? last + period_of(rate_hz_) : Clock::now();
      }
      const double rate = paced_ ? rate_hz_ : 0.0;
      if (rate <= 0.0 || Clock::now() >= due) return rate;
      wake_.wait_until(lock, due, [this] { return stop_ || rate_changed_; });
    }
  }

  void run() {
    auto due = Clock::now();
    auto last = due;
    report_ns_ = rt::steady_now_ns();
    for (;;) {
      const std::optional<double> rate = wait_for_next(due, last);
      if (!rate) break;
      last = Clock::now();
      if (*rate > 0.0) {
        const auto period = period_of(*rate);
        due += period;
        // Behind by more than a period (a slow read or publish): restart the schedule rather
        // than publish a burst to catch up.
        if (Clock::now() > due + period) due = Clock::now() + period;
      }
      try {
        if (!capture_one()) break;
      } catch (const std::exception& e) {
        // Nothing may escape the thread; one failed publish must not end the capture.
        ++errors_;
        logger().error("capture: %s", e.what());
      }
      report();
    }
  }

  // One read and publish; false at the end of a non-looping file source.
  bool capture_one() {
    const std::int64_t t0 = rt::steady_now_ns();
    Frame frame = source_->read();
    // Stamp = when the frame was obtained, the closest the node's clock gets to exposure time.
    const rt::Time stamp = now();
    const std::int64_t t1 = rt::steady_now_ns();
    read_ms_sum_ += static_cast<double>(t1 - t0) * 1e-6;
    if (frame.end) {
      logger().info("end of %s after %llu frames (%llu errors)", source_->description().c_str(),
                    static_cast<unsigned long long>(frames_), static_cast<unsigned long long>(errors_));
      return false;
    }
    if (!frame.outcome.ok()) {
      ++errors_;
      // Throttled: a camera that stopped would otherwise flood the log at frame rate.
      if (errors_ <= 10 || errors_ % 100 == 0) {
        logger().warn("frame skipped (%llu errors so far): %s", static_cast<unsigned long long>(errors_),
                      frame.outcome.to_string().c_str());
      }
      return true;
    }
    const auto s = stamp.to_msg();
    auto image = conv::to_image_msg(frame.image, source_->encoding());
    image->header().stamp(s);
    image->header().frame_id(frame_id_);
    auto info = std::make_unique<sensor_msgs::msg::CameraInfo>(camera_info_);
    info->header().stamp(s);
    // camera_info first: a consumer that needs the calibration has it when the image arrives.
    info_pub_->publish(std::move(info));
    image_pub_->publish(std::move(image));
    ++frames_;
    ++interval_frames_;
    publish_ms_sum_ += static_cast<double>(rt::steady_now_ns() - t1) * 1e-6;
    return true;
  }

  void report() {
    const double report_period_s = report_period_s_.load();
    if (report_period_s <= 0.0) return;
    const std::int64_t t = rt::steady_now_ns();
    const double dt = static_cast<double>(t - report_ns_) * 1e-9;
    if (dt < report_period_s) return;
    const double n = static_cast<double>(std::max<std::uint64_t>(interval_frames_, 1));
    logger().info("%llu frames, %.1f fps, read %.2f ms, convert+publish %.2f ms (mean), %llu errors",
                  static_cast<unsigned long long>(frames_), static_cast<double>(interval_frames_) / dt,
                  read_ms_sum_ / n, publish_ms_sum_ / n, static_cast<unsigned long long>(errors_));
    report_ns_ = t;
    interval_frames_ = 0;
    read_ms_sum_ = publish_ms_sum_ = 0.0;
  }

  node_common::SettingsParameters<CaptureSettings> settings_;
  node_common::SettingsParameters<CaptureNodeSettings> node_settings_;
  std::unique_ptr<FrameSource> source_;
  sensor_msgs::msg::CameraInfo camera_info_;
  std::string frame_id_;
  bool paced_ = false;
  std::atomic<double> report_period_s_{5.0};

  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> image_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::CameraInfo>> info_pub_;

  // Statistics: written by the capture thread only.
  std::uint64_t frames_ = 0;
  std::uint64_t errors_ = 0;
  std::uint64_t interval_frames_ = 0;
  double read_ms_sum_ = 0.0;
  double publish_ms_sum_ = 0.0;
  std::int64_t report_ns_ = 0;

  std::mutex mutex_;  // guards the three below: the capture thread waits on them, a change sets them
  std::condition_variable wake_;
  bool stop_ = false;
  double rate_hz_ = 0.0;       // live: playback rate of a file source, Hz (0: unpaced)
  bool rate_changed_ = false;  // the capture thread re-plans its next frame
  std::thread thread_;         // last member: started last in the constructor, joined first
};

}  // namespace mpar::camera_capture

MPAR_REGISTER_COMPONENT(mpar::camera_capture::CameraCaptureComponent)
