// SPDX-License-Identifier: Apache-2.0
// apriltag_detector component: AprilTag 3 on camera/image_raw -> tags/detections.
#include <atomic>
#include <mutex>

#include <mpar/apriltag_detector/detector.hpp>
#include <mpar/apriltag_detector/overlay.hpp>
#include <mpar/apriltag_detector/tag_predictor.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::apriltag {

class AprilTagDetectorComponent : public rt::Node {
 public:
  explicit AprilTagDetectorComponent(const rt::NodeOptions& options)
      : rt::Node(options), settings_(*this, detector_parameters()), detector_(settings_.current()) {
    // Thresholds change between frames (live() in the table); the rest needs a restart.
    settings_.on_change([this](const DetectorSettings& s) {
      std::lock_guard<std::mutex> lock(detector_mutex_);
      detector_.update_live_settings(s);
    });
    detections_pub_ =
        create_publisher<apriltag_msgs::msg::AprilTagDetectionArray>("tags/detections", rt::QoS().keep_last(10));
    overlay_pub_ = create_publisher<sensor_msgs::msg::Image>("tags/overlay", rt::QoS().keep_last(2));
    image_sub_ = create_subscription<sensor_msgs::msg::Image>(
        "camera/image_raw", rt::QoS::sensor_data(),
        [this](const std::shared_ptr<const sensor_msgs::msg::Image>& msg) { on_image(*msg); });
  }

 private:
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
    DetectResult result;
    {
      // Windows around where the last frames' tags will be at this frame's stamp (core logic).
      const double stamp_s = rt::Time::from_msg(msg.header().stamp()).seconds();
      std::lock_guard<std::mutex> lock(detector_mutex_);
      result = detector_.detect(image, msg.encoding(), predictor_.predict(stamp_s, detector_.settings().window));
      if (result.outcome.ok()) predictor_.observe(stamp_s, result.detections);
    }
    if (!result.outcome.ok()) {
      ++bad_frames_;
      logger().error("camera/image_raw frame dropped: %s", result.outcome.to_string().c_str());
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
    logger().debug("%zu tags in %.2f ms (decimate %.1f, %s, %zu windows, fallback %s)", result.detections.size(),
                   static_cast<double>(rt::steady_now_ns() - t0) * 1e-6, result.quad_decimate, to_string(result.mode),
                   result.windows.size(), to_string(result.fallback));
  }

  node_common::SettingsParameters<DetectorSettings> settings_;
  std::mutex detector_mutex_;  // the subscription's thread detects, a parameter change updates
  Detector detector_;
  TagPredictor predictor_;  // under detector_mutex_ as well
  std::atomic<std::uint64_t> bad_frames_{0};
  std::shared_ptr<rt::Publisher<apriltag_msgs::msg::AprilTagDetectionArray>> detections_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> overlay_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> image_sub_;
};

}  // namespace mpar::apriltag

MPAR_REGISTER_COMPONENT(mpar::apriltag::AprilTagDetectorComponent)
