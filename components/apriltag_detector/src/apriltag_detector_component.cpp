// apriltag_detector component: AprilTag 3 on camera/image_raw -> tags/detections.
#include <atomic>

#include <mpar/apriltag_detector/detector.hpp>
#include <mpar/apriltag_detector/overlay.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::apriltag {

class AprilTagDetectorComponent : public rt::Node {
 public:
  explicit AprilTagDetectorComponent(const rt::NodeOptions& options) : rt::Node(options), detector_(read_settings()) {
    detections_pub_ = create_publisher<apriltag_msgs::msg::AprilTagDetectionArray>("tags/detections", rt::QoS().keep_last(10));
    overlay_pub_ = create_publisher<sensor_msgs::msg::Image>("tags/overlay", rt::QoS().keep_last(2));
    image_sub_ = create_subscription<sensor_msgs::msg::Image>(
        "camera/image_raw", rt::QoS::sensor_data(),
        [this](const std::shared_ptr<const sensor_msgs::msg::Image>& msg) { on_image(*msg); });
  }

 private:
  DetectorSettings read_settings() {
    DetectorSettings s;
    rt::ParameterDescriptor family;
    family.choices = supported_families();
    s.family = declare_parameter<std::string>("family", s.family, family);
    // Descriptions say what each setting trades (README "Parameters"); defaults from DetectorSettings.
    rt::ParameterDescriptor decimate;
    decimate.min = 1.0;
    decimate.description = "quad search on an image decimated by this factor (1.5 or whole): faster, but tags below ~10 px x factor are lost";
    s.quad_decimate = declare_parameter<double>("quad_decimate", s.quad_decimate, decimate);
    rt::ParameterDescriptor threads;
    threads.min = 1;
    threads.max = 64;
    s.nthreads = static_cast<int>(declare_parameter<int>("nthreads", s.nthreads, threads));
    rt::ParameterDescriptor sigma;
    sigma.min = 0.0;
    sigma.description = "blur of the quad-search image, px (< 0.5 = off): less noise, fewer small tags";
    s.quad_sigma_px = declare_parameter<double>("quad_sigma_px", s.quad_sigma_px, sigma);
    rt::ParameterDescriptor refine;
    refine.description = "re-fit quad edges on the full image: accurate corners when decimating";
    s.refine_edges = declare_parameter<bool>("refine_edges", s.refine_edges, refine);
    rt::ParameterDescriptor contrast;
    contrast.min = 0;
    contrast.max = 255;
    contrast.description = "grey-level contrast below which the quad search ignores a region: faster on noise, loses faint tags";
    s.min_white_black_diff =
        static_cast<int>(declare_parameter<int>("min_white_black_diff", s.min_white_black_diff, contrast));
    rt::ParameterDescriptor hamming;
    hamming.min = 0;
    hamming.max = 3;
    s.max_hamming = static_cast<int>(declare_parameter<int>("max_hamming", s.max_hamming, hamming));
    rt::ParameterDescriptor sharpening;
    sharpening.min = 0.0;
    s.decode_sharpening = declare_parameter<double>("decode_sharpening", s.decode_sharpening, sharpening);
    rt::ParameterDescriptor margin;
    margin.min = 0.0;
    s.min_decision_margin = declare_parameter<double>("min_decision_margin", s.min_decision_margin, margin);
    rt::ParameterDescriptor adaptive;
    adaptive.description = "choose decimation per frame in [quad_decimate, quad_decimate_max] from recent tag sizes";
    s.adaptive_decimation = declare_parameter<bool>("adaptive_decimation", s.adaptive_decimation, adaptive);
    rt::ParameterDescriptor decimate_max;
    decimate_max.min = 1.0;
    s.quad_decimate_max = declare_parameter<double>("quad_decimate_max", s.quad_decimate_max, decimate_max);
    rt::ParameterDescriptor edge;
    edge.min = 0.0;
    edge.description = "adaptive: smallest recent tag's edge kept on the decimated image, px";
    s.adaptive_min_tag_edge_px = declare_parameter<double>("adaptive_min_tag_edge_px", s.adaptive_min_tag_edge_px, edge);
    rt::ParameterDescriptor window;
    window.min = 1;
    window.max = 1000;
    s.adaptive_window_frames = static_cast<int>(declare_parameter<int>("adaptive_window_frames", s.adaptive_window_frames, window));
    rt::ParameterDescriptor every;
    every.min = 0;
    every.max = 1000;
    every.description = "adaptive: every n-th frame searched at quad_decimate to find new far tags (0 = never)";
    s.adaptive_full_search_every =
        static_cast<int>(declare_parameter<int>("adaptive_full_search_every", s.adaptive_full_search_every, every));
    s.validate("node '" + fully_qualified_name() + "'");
    return s;
  }

  void on_image(const sensor_msgs::msg::Image& msg) {
    const std::int64_t t0 = rt::steady_now_ns();
    cv::Mat image;
    try {
      image = conv::view(msg);
    } catch (const conv::ImageError& e) {
      ++bad_frames_;
      logger().error("camera/image_raw frame dropped: %s (%llu bad frames)", e.what(),
                     static_cast<unsigned long long>(bad_frames_.load()));
      return;
    }
    const DetectResult result = detector_.detect(image, msg.encoding());
    if (!result.ok) {
      ++bad_frames_;
      logger().error("camera/image_raw frame dropped: %s", result.error.c_str());
      return;
    }
    auto out = std::make_unique<apriltag_msgs::msg::AprilTagDetectionArray>();
    out->header(msg.header());
    for (const auto& d : result.detections) {
      apriltag_msgs::msg::AprilTagDetection a;
      a.family(d.family);
      a.id(d.id);
      a.hamming(d.hamming);
      a.goodness(static_cast<float>(d.goodness));
      a.decision_margin(static_cast<float>(d.decision_margin));
      a.centre().x(d.centre_px.x);
      a.centre().y(d.centre_px.y);
      for (std::size_t i = 0; i < 4; ++i) {
        a.corners()[i].x(d.corners_px[i].x);
        a.corners()[i].y(d.corners_px[i].y);
      }
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) a.homography()[static_cast<std::size_t>(r * 3 + c)] = d.homography(r, c);
      }
      out->detections().push_back(a);
    }
    detections_pub_->publish(std::move(out));
    // The overlay costs a copy and drawing: only while someone looks at it.
    if (overlay_pub_->subscription_count() > 0) {
      cv::Mat overlay = make_overlay(image, msg.encoding(), result.detections);
      if (!overlay.empty()) {
        auto o = conv::to_image_msg(overlay, "bgr8");
        o->header(msg.header());
        overlay_pub_->publish(std::move(o));
      }
    }
    logger().debug("%zu tags in %.2f ms (decimate %.1f)", result.detections.size(),
                   static_cast<double>(rt::steady_now_ns() - t0) * 1e-6, result.quad_decimate);
  }

  Detector detector_;
  std::atomic<std::uint64_t> bad_frames_{0};
  std::shared_ptr<rt::Publisher<apriltag_msgs::msg::AprilTagDetectionArray>> detections_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> overlay_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> image_sub_;
};

}  // namespace mpar::apriltag

MPAR_REGISTER_COMPONENT(mpar::apriltag::AprilTagDetectorComponent)
