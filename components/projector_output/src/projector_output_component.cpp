// projector_output component: shows projector/image on the projector (a display), writes it to
// files, or drops it; reports frame timing.
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/projector_output/frame_sink.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::projector_output {

class ProjectorOutputComponent : public rt::Node {
 public:
  explicit ProjectorOutputComponent(const rt::NodeOptions& options) : rt::Node(options) {
    SinkSettings s;
    rt::ParameterDescriptor sink;
    sink.choices = {"null", "file", "window"};
    s.sink = declare_parameter<std::string>("sink", s.sink, sink);
    s.output_dir = declare_parameter<std::string>("output_dir", s.output_dir);
    rt::ParameterDescriptor positive;
    positive.min = 1;
    s.file_every_n = static_cast<int>(declare_parameter<int>("file_every_n", s.file_every_n, positive));
    rt::ParameterDescriptor non_negative;
    non_negative.min = 0;
    s.max_files = static_cast<int>(declare_parameter<int>("max_files", s.max_files, non_negative));
    s.window_name = declare_parameter<std::string>("window_name", s.window_name);
    s.screen_x = static_cast<int>(declare_parameter<int>("screen_x", s.screen_x));
    s.screen_y = static_cast<int>(declare_parameter<int>("screen_y", s.screen_y));
    s.fullscreen = declare_parameter<bool>("fullscreen", s.fullscreen);
    rt::ParameterDescriptor report;
    report.min = 0.0;
    report_period_s_ = declare_parameter<double>("report_period_s", 5.0, report);
    s.validate("node '" + fully_qualified_name() + "'");
    sink_ = make_sink(s);
    sub_ = create_subscription<sensor_msgs::msg::Image>(
        "projector/image", rt::QoS().keep_last(2),
        [this](const std::shared_ptr<const sensor_msgs::msg::Image>& m) { on_frame(*m); });
  }

 private:
  void on_frame(const sensor_msgs::msg::Image& m) {
    const cv::Mat frame = conv::view(m);  // throws ImageError: logged and dropped by the runtime
    if (m.encoding() != "bgr8") throw conv::ImageError("projector/image must be bgr8, got '" + m.encoding() + "'");
    std::string error;
    if (!sink_->show(frame, frames_, error)) logger().error("%s", error.c_str());
    const std::int64_t t = rt::steady_now_ns();
    if (last_ns_ > 0) {
      const double dt = static_cast<double>(t - last_ns_) * 1e-6;
      sum_ms_ += dt;
      max_ms_ = std::max(max_ms_, dt);
      ++intervals_;
    }
    last_ns_ = t;
    ++frames_;
    if (report_period_s_ > 0 && static_cast<double>(t - report_ns_) * 1e-9 >= report_period_s_ && intervals_ > 0) {
      logger().info("%llu frames, %.1f fps, interval mean %.1f ms max %.1f ms", static_cast<unsigned long long>(frames_),
                    1000.0 * static_cast<double>(intervals_) / sum_ms_, sum_ms_ / static_cast<double>(intervals_), max_ms_);
      report_ns_ = t;
      sum_ms_ = max_ms_ = 0.0;
      intervals_ = 0;
    }
  }

  std::unique_ptr<FrameSink> sink_;
  double report_period_s_ = 5.0;
  std::uint64_t frames_ = 0, intervals_ = 0;
  std::int64_t last_ns_ = 0, report_ns_ = 0;
  double sum_ms_ = 0.0, max_ms_ = 0.0;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> sub_;
};

}  // namespace mpar::projector_output

MPAR_REGISTER_COMPONENT(mpar::projector_output::ProjectorOutputComponent)
