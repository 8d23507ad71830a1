// SPDX-License-Identifier: Apache-2.0
// The latency_calibration node composed in-process with a camera-projector model of the test's
// own (not the simulator), in real time on the system clock: the model's camera ticks at 29.97 Hz,
// each frame integrates what the model projector showed over a 16 ms exposure and is published
// 4 ms after its exposure ended; a projector/image arriving at t is on the wall from the first
// 60 Hz refresh at or after t plus the display lag, until the next one. The node must recover the
// lag + the mean refresh wait (+ the in-process delivery, measured) within 2 ms and write the YAML.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>

#include <mpar/conversions/image.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

#include "../src/node/latency_calibration_component.hpp"

using namespace mpar;
using namespace std::chrono_literals;

namespace {

constexpr double kExposureS = 0.016;
constexpr double kTransferS = 0.004;
constexpr double kRefreshHz = 60.0;
constexpr double kLagS = 0.025;
constexpr double kDarkGrey = 30.0;
constexpr double kBrightGrey = 210.0;

// The model rig: camera frames from a wall timer, projector frames latched at refresh boundaries.
class ModelRig {
 public:
  explicit ModelRig(const std::string& ns) {
    rt::NodeOptions o;
    o.name = "model_rig";
    o.namespace_ = ns;
    node_ = std::make_shared<rt::Node>(o);
    info_pub_ =
        node_->create_publisher<sensor_msgs::msg::CameraInfo>("projector/camera_info", rt::QoS::transient_local());
    image_pub_ = node_->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS::sensor_data());
    projector_sub_ = node_->create_subscription<sensor_msgs::msg::Image>(
        "projector/image", rt::QoS().keep_last(10),
        [this](const std::shared_ptr<const sensor_msgs::msg::Image>& m) { on_projector(*m); });
    sensor_msgs::msg::CameraInfo info;
    info.width(64);
    info.height(36);
    info_pub_->publish(info);
  }
  void start() {
    timer_ =
        node_->create_wall_timer(std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / 29.97)), [this] { tick(); });
  }
  const std::shared_ptr<rt::Node>& node() const { return node_; }
  std::vector<double> flip_arrivals_s() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return arrivals_;
  }

 private:
  struct Shown {
    double from_s;
    bool bright;
  };

  void on_projector(const sensor_msgs::msg::Image& msg) {
    const double arrival = node_->now().seconds();
    const cv::Mat image = conv::view(msg);
    const bool bright = cv::mean(image)[0] > 128.0;
    const double period = 1.0 / kRefreshHz;
    const double onset = std::ceil(arrival / period - 1e-9) * period + kLagS;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!shown_.empty() && shown_.back().bright == bright) return;  // the same level: no change
    shown_.push_back({onset, bright});
    arrivals_.push_back(arrival);
  }

  double bright_time(double a, double b) const {
    double t = 0.0;
    for (std::size_t i = 0; i < shown_.size(); ++i) {
      if (!shown_[i].bright) continue;
      const double until = i + 1 < shown_.size() ? shown_[i + 1].from_s : 1e300;
      t += std::max(0.0, std::min(b, until) - std::max(a, shown_[i].from_s));
    }
    return t;
  }

  void tick() {
    // The exposure ended kTransferS ago: every projector frame that could light it has arrived
    // (an onset is at least the lag after its arrival).
    const double stamp = node_->now().seconds() - kTransferS - 0.5 * kExposureS;
    double fraction = 0.0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      fraction = bright_time(stamp - 0.5 * kExposureS, stamp + 0.5 * kExposureS) / kExposureS;
    }
    const double grey = kDarkGrey + (kBrightGrey - kDarkGrey) * fraction + noise_(rng_);
    // mono16 keeps the sub-grey level of the partial exposures (mean_grey scales it to 0-255).
    cv::Mat frame(36, 64, CV_16UC1, cv::Scalar(std::clamp(grey, 0.0, 255.0) * 65535.0 / 255.0));
    auto msg = conv::to_image_msg(frame, "mono16");
    msg->header().stamp(rt::Time{static_cast<std::int64_t>(std::llround(stamp * 1e9))}.to_msg());
    msg->header().frame_id("camera_optical_frame");
    image_pub_->publish(std::move(msg));
  }

  std::shared_ptr<rt::Node> node_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::CameraInfo>> info_pub_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>> image_pub_;
  std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> projector_sub_;
  std::shared_ptr<rt::Timer> timer_;
  mutable std::mutex mutex_;
  std::vector<Shown> shown_;
  std::vector<double> arrivals_;
  std::mt19937_64 rng_{11};
  std::normal_distribution<double> noise_{0.0, 1.0};
};

TEST(LatencyCalibrationNode, RecoversTheModelledLatencyAndWritesTheResult) {
  const std::string ns = "/latency_calibration_node_test_" + std::to_string(::getpid());
  const std::string output = ::testing::TempDir() + "latency_node_" + std::to_string(::getpid()) + ".yaml";
  ModelRig rig(ns);
  rt::NodeOptions o;
  o.name = "latency_calibration";
  o.namespace_ = ns;
  o.parameter_overrides = {{"flips", "40"},
                           {"camera_exposure_s", std::to_string(kExposureS)},
                           {"output_file", output},
                           {"shutdown_when_done", "false"}};
  auto node = std::make_shared<latency_calibration::LatencyCalibrationComponent>(o);
  rt::Executor executor(2);
  executor.add_node(rig.node());
  executor.add_node(node);
  executor.start();
  rig.start();
  // 40 flips x 6 frames at 30 Hz: about 9 s.
  ASSERT_TRUE(node->wait_finished(60s));
  executor.stop();
  const latency_calibration::LatencyResult r = node->result();
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  // In-process delivery from the node's publish to the model's arrival (part of the latency the
  // node measures), matched flip by flip.
  const std::vector<double> arrivals = rig.flip_arrivals_s();
  std::vector<double> delivery;
  for (std::size_t i = 0; i < r.flips.size() && i + 1 < arrivals.size(); ++i) {
    delivery.push_back(arrivals[i + 1] - r.flips[i].flip.published_s);
  }
  ASSERT_FALSE(delivery.empty());
  std::sort(delivery.begin(), delivery.end());
  const double delivery_s = delivery[delivery.size() / 2];
  const double expected_s = kLagS + 0.5 / kRefreshHz + delivery_s;
  std::printf("node: %.3f ms (expected %.3f incl. delivery %.3f ms), lag %.3f ms, refresh %.4f ms, %d used / %d seen\n",
              r.publish_to_photon_s * 1e3, expected_s * 1e3, delivery_s * 1e3, r.display_lag_s * 1e3,
              r.refresh_period_s * 1e3, r.flips_used, r.flips_seen);
  EXPECT_GE(delivery.front(), 0.0);
  EXPECT_LT(delivery_s, 2e-3);
  EXPECT_NEAR(r.publish_to_photon_s, expected_s, 2e-3);
  EXPECT_EQ(r.flips_published, 40);
  EXPECT_GE(r.flips_seen, 38);
  EXPECT_TRUE(r.sub_frame);

  std::ifstream in(output);
  ASSERT_TRUE(in.good()) << output;
  std::stringstream text;
  text << in.rdbuf();
  const std::string yaml = text.str();
  const auto at = yaml.find("publish_to_photon_s: ");
  ASSERT_NE(at, std::string::npos) << yaml;
  EXPECT_NEAR(std::stod(yaml.substr(at + 21)), r.publish_to_photon_s, 1e-6);
  EXPECT_NE(yaml.find("outcome: ok"), std::string::npos);
  EXPECT_NE(yaml.find("date: \""), std::string::npos);
  std::remove(output.c_str());
}

}  // namespace
