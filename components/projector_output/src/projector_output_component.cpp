// SPDX-License-Identifier: Apache-2.0
// projector_output component: shows projector/image on the projector (a display), writes it to
// files, or drops it; reports frame timing.
#include <atomic>
#include <mutex>

#include <mpar/conversions/image.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/projector_output/frame_sink.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::projector_output {

class ProjectorOutputComponent : public rt::Node {
 public:
  explicit ProjectorOutputComponent(const rt::NodeOptions& options)
      : rt::Node(options),
        sink_settings_(*this, sink_parameters()),
        node_settings_(*this, output_node_parameters()),
        sink_(make_sink(sink_settings_.current())),
        report_period_s_(node_settings_.current().report_period_s) {
    // The file sink's every-n and limit change between frames (live() in the table); the rest
    // needs a new sink, i.e. a restart.
    sink_settings_.on_change([this](const SinkSettings& s) {
      std::lock_guard<std::mutex> lock(sink_mutex_);
      sink_->update_live_settings(s);
    });
    node_settings_.on_change([this](const OutputNodeSettings& s) { report_period_s_.store(s.report_period_s); });
    sub_ = create_subscription<sensor_msgs::msg::Image>(
        "projector/image", rt::QoS().keep_last(2),
        [this](const std::shared_ptr<const sensor_msgs::msg::Image>& m) { on_frame(*m); });
  }

 private:
  void on_frame(const sensor_msgs::msg::Image& m) {
    const cv::Mat frame = conv::view(m);  // throws ImageError: logged and dropped by the runtime
    if (m.encoding() != "bgr8") throw conv::ImageError("projector/image must be bgr8, got '" + m.encoding() + "'");
    Outcome shown;
    {
      std::lock_guard<std::mutex> lock(sink_mutex_);
      shown = sink_->show(frame, frames_);
    }
    if (!shown.ok())
      logger().error("frame %llu: %s", static_cast<unsigned long long>(frames_), shown.to_string().c_str());
    const std::int64_t t = rt::steady_now_ns();
    if (last_ns_ > 0) {
      const double dt = static_cast<double>(t - last_ns_) * 1e-6;
      sum_ms_ += dt;
      max_ms_ = std::max(max_ms_, dt);
      ++intervals_;
    }
    last_ns_ = t;
    ++frames_;
    const double report_period_s = report_period_s_.load();
    if (report_period_s > 0 && static_cast<double>(t - report_ns_) * 1e-9 >= report_period_s && intervals_ > 0) {
      logger().info("%llu frames, %.1f fps, interval mean %.1f ms max %.1f ms",
                    static_cast<unsigned long long>(frames_), 1000.0 * static_cast<double>(intervals_) / sum_ms_,
                    sum_ms_ / static_cast<double>(intervals_), max_ms_);
      report_ns_ = t;
      sum_ms_ = max_ms_ = 0.0;
      intervals_ = 0;
    }
  }

  node_common::SettingsParameters<SinkSettings> sink_settings_;
  node_common::SettingsParameters<OutputNodeSettings> node_settings_;
  std::mutex sink_mutex_;  // the subscription's thread shows, a parameter change updates
  std::unique_ptr<FrameSink> sink_;
  std::atomic<double> report_period_s_;
  std::uint64_t frames_ = 0, intervals_ = 0;
  std::int64_t last_ns_ = 0, report_ns_ = 0;
  double sum_ms_ = 0.0, max_ms_ = 0.0;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> sub_;
};

}  // namespace mpar::projector_output

MPAR_REGISTER_COMPONENT(mpar::projector_output::ProjectorOutputComponent)
