// SPDX-License-Identifier: Apache-2.0
// The sim_rig component in-process next to a listener: a live rate_hz change moves the period of
// camera/image_raw, restart-only settings (the scene, the renderer's) are refused; in lock-step
// with configured delays, ground_truth/projector/shown gives the modelled intervals on the wall;
// a base-anchored rig publishes odom, imu and base_link -> camera.
#include <gtest/gtest.h>

#include <mpar_test/inbox.hpp>

#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <mpar/msgs/mpar_msgs/ProjectorShown.hpp>
#include <mpar/msgs/nav_msgs/Odometry.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/sensor_msgs/Imu.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

// Relative parameter paths (params/...) resolve against the share directory: the source tree
// has the same layout. Set before any test (and any thread) runs.
const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SOURCE_DIR, 1) == 0; }();

double stamp_ns(const sensor_msgs::msg::Image& m) {
  return static_cast<double>(m.header().stamp().sec()) * 1e9 + static_cast<double>(m.header().stamp().nanosec());
}

// Median interval in ms between the stamps of consecutive images in [first, last]. Real time
// stamps a frame with its tick's mid-exposure time, but a tick delayed by a slow render (the first
// frames compile shaders) moves one stamp: the median ignores it where a mean over a few frames
// would not.
double median_period_ms(const std::vector<std::shared_ptr<const sensor_msgs::msg::Image>>& images, std::size_t first,
                        std::size_t last) {
  std::vector<double> dt;
  for (std::size_t i = first; i < last; ++i) dt.push_back((stamp_ns(*images[i + 1]) - stamp_ns(*images[i])) * 1e-6);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

TEST(SimRigNode, LiveRateChangesThePeriodAndRestartOnlySettingsAreRefused) {
  ASSERT_TRUE(kShareDirSet);
  rt::NodeOptions lo;
  lo.name = "listener";
  lo.namespace_ = "/sim_live_rate";
  auto listener = std::make_shared<rt::Node>(lo);
  mpar_test::Inbox<sensor_msgs::msg::Image> images;
  auto sub = listener->create_subscription<sensor_msgs::msg::Image>("camera/image_raw", rt::QoS().keep_last(100),
                                                                    [&](const auto& m) { images.push(m); });
  rt::load_component_library("mpar::sim_rig::SimRigComponent");
  rt::NodeOptions o;
  o.name = "sim_rig";
  o.namespace_ = "/sim_live_rate";
  o.parameter_overrides = {{"rate_hz", "5.0"}, {"publish_depth", "false"}, {"wait_for_subscribers", "1"}};
  auto sim = rt::make_component("mpar::sim_rig::SimRigComponent", o);
  rt::Executor executor(2);
  executor.add_node(listener);
  executor.add_node(sim);
  executor.start();

  constexpr std::size_t kBefore = 9;
  ASSERT_TRUE(images.wait_for(kBefore, 30s)) << images.size() << " images";
  // Restart-only: the scene and the renderer (its GL objects exist) stay as they were.
  EXPECT_FALSE(sim->try_set_parameter("scene_file", std::string("params/scene_corner.yaml")).successful);
  EXPECT_FALSE(sim->try_set_parameter("renderer.max_anisotropy", std::int64_t{1}).successful);
  EXPECT_EQ(sim->get_parameter<std::int64_t>("renderer.max_anisotropy"), 4);
  const auto r = sim->try_set_parameter("rate_hz", 12.5);
  ASSERT_TRUE(r.successful) << r.reason;
  const std::size_t changed_at = images.size();
  constexpr std::size_t kAfter = 13;
  ASSERT_TRUE(images.wait_for(changed_at + kAfter, 30s)) << images.size() << " images";
  executor.stop();
  const auto got = images.snapshot();
  // The first frame after the change may still be on the old timer; the next ones are not.
  const double before_ms = median_period_ms(got, 2, kBefore - 1);
  const double after_ms = median_period_ms(got, changed_at + 2, changed_at + kAfter - 1);
  std::printf("sim_rig period at 5 Hz: %.2f ms, after a live change to 12.5 Hz: %.2f ms\n", before_ms, after_ms);
  // Median intervals measured 199.9..203.7 / 79.4..80.4 ms over 3 runs at load 2.2, and 215 ms once
  // at load ~4, while a frame's stamp followed its render time; since the time model the stamp is
  // the tick's mid-exposure time (measured 200.00 / 80.01 ms at load 2.7). The timer keeps an
  // absolute schedule, but a late tick still moves a stamp; 30 ms stays far from the other rate.
  EXPECT_NEAR(before_ms, 200.0, 30.0);
  EXPECT_NEAR(after_ms, 80.0, 30.0);
}

std::int64_t ns_of(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * 1000000000LL + static_cast<std::int64_t>(t.nanosec());
}

// The test answers every camera frame at once with a projector frame of the same stamp; the sim
// models exposure 8 ms (stamp = its middle), transfer 3 ms, processing 10.5 ms: the answer to the
// frame stamped t counts as published at t + 17.5 ms, is latched at the next 60 Hz boundary
// (one refresh after t + 1/60 at 30 Hz stamps) and lit 7 ms later, until the next answer is.
TEST(SimRigNode, LockStepShownIntervalsAreTheModelledOnes) {
  ASSERT_TRUE(kShareDirSet);
  const std::string ns = "/sim_shown";
  rt::NodeOptions lo;
  lo.name = "pipeline";
  lo.namespace_ = ns;
  auto pipeline = std::make_shared<rt::Node>(lo);
  auto projector_pub = pipeline->create_publisher<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(2));
  std::atomic<int> answered{0};
  auto image_sub = pipeline->create_subscription<sensor_msgs::msg::Image>(
      "camera/image_raw", rt::QoS().keep_last(5), [&](const std::shared_ptr<const sensor_msgs::msg::Image>& m) {
        auto out = std::make_unique<sensor_msgs::msg::Image>();
        out->header().stamp(m->header().stamp());
        out->header().frame_id("projector_optical_frame");
        out->width(1920);
        out->height(1080);
        out->encoding("bgr8");
        out->step(1920 * 3);
        out->data().assign(static_cast<std::size_t>(1920 * 1080 * 3), static_cast<std::uint8_t>(answered * 10 % 250));
        ++answered;
        projector_pub->publish(std::move(out));
      });
  mpar_test::Inbox<mpar_msgs::msg::ProjectorShown> shown;
  auto shown_sub = pipeline->create_subscription<mpar_msgs::msg::ProjectorShown>(
      "ground_truth/projector/shown", rt::QoS().keep_last(50), [&](const auto& m) { shown.push(m); });
  rt::load_component_library("mpar::sim_rig::SimRigComponent");
  rt::NodeOptions o;
  o.name = "sim_rig";
  o.namespace_ = ns;
  o.parameter_overrides = {{"mode", "lockstep"},
                           {"rate_hz", "30.0"},
                           {"publish_depth", "false"},
                           {"wait_for_subscribers", "1"},
                           {"max_steps", "16"},
                           {"camera_exposure_s", "0.008"},
                           {"exposure_samples", "2"},
                           {"transfer_delay_s", "0.003"},
                           {"processing_delay_s", "0.0105"},
                           {"display_lag_s", "0.007"},
                           {"projector_refresh_hz", "60.0"},
                           {"shown_samples", "3"}};
  auto sim = rt::make_component("mpar::sim_rig::SimRigComponent", o);
  rt::Executor executor(2);
  executor.add_node(pipeline);
  executor.add_node(sim);
  executor.start();
  // 16 steps answered: the intervals of answers 0..13 have ended by step 15's exposure.
  constexpr std::size_t kIntervals = 13;
  ASSERT_TRUE(shown.wait_for(kIntervals, 60s)) << shown.size() << " intervals, " << answered.load() << " answers";
  executor.stop();
  const auto got = shown.snapshot();
  const double delay_s = 0.004 + 0.003 + 0.0105;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& m = *got[i];
    const std::int64_t stamp_ns = ns_of(m.header().stamp());
    // Stamps are k / 30 s: frame i answers step i.
    EXPECT_EQ(stamp_ns, std::llround(static_cast<double>(i) / 30.0 * 1e9)) << i;
    const double published_s = static_cast<double>(stamp_ns) * 1e-9 + delay_s;
    const double latched_s = std::ceil((published_s - 1e-9) * 60.0) / 60.0;
    EXPECT_EQ(ns_of(m.published()), std::llround(published_s * 1e9)) << i;
    EXPECT_EQ(ns_of(m.shown_from()), std::llround((latched_s + 0.007) * 1e9)) << i;
    // 17.5 ms is past the 60 Hz boundary after the stamp: two refreshes after it.
    EXPECT_EQ(ns_of(m.shown_from()), std::llround((static_cast<double>(2 * i + 2) / 60.0 + 0.007) * 1e9)) << i;
    if (i + 1 < got.size()) {
      EXPECT_EQ(ns_of(m.shown_until()), ns_of(got[i + 1]->shown_from())) << i;
    }
    ASSERT_EQ(m.sample_times().size(), 3u);
    ASSERT_EQ(m.world_projector().size(), 3u);
    EXPECT_EQ(ns_of(m.sample_times().front()), ns_of(m.shown_from())) << i;
    EXPECT_EQ(ns_of(m.sample_times().back()), ns_of(m.shown_until())) << i;
    EXPECT_EQ(m.header().frame_id(), "world");
    EXPECT_GT(m.fx_px(), 100.0);
  }
}

// The answerer of the lock-step tests: a projector frame with the camera frame's stamp.
std::shared_ptr<rt::Subscription<sensor_msgs::msg::Image>> answer_every_frame(
    const std::shared_ptr<rt::Node>& node, const std::shared_ptr<rt::Publisher<sensor_msgs::msg::Image>>& pub) {
  return node->create_subscription<sensor_msgs::msg::Image>(
      "camera/image_raw", rt::QoS().keep_last(5), [pub](const std::shared_ptr<const sensor_msgs::msg::Image>& m) {
        auto out = std::make_unique<sensor_msgs::msg::Image>();
        out->header().stamp(m->header().stamp());
        out->width(1920);
        out->height(1080);
        out->encoding("bgr8");
        out->step(1920 * 3);
        out->data().assign(static_cast<std::size_t>(1920 * 1080 * 3), std::uint8_t{90});
        pub->publish(std::move(out));
      });
}

// params/sim_rig_motion.yaml moves base_link: 11 lock-step steps at 30 Hz (last frame 1/3 s)
// publish the 100 Hz odometry and 200 Hz IMU samples stamped up to then, base_link -> camera is
// on tf_static, and the shown intervals name the trajectory's phase.
TEST(SimRigNode, BaseAnchoredRigPublishesOdometryImuAndTheBaseTransform) {
  ASSERT_TRUE(kShareDirSet);
  const std::string ns = "/sim_motion";
  rt::NodeOptions lo;
  lo.name = "pipeline";
  lo.namespace_ = ns;
  auto pipeline = std::make_shared<rt::Node>(lo);
  auto projector_pub = pipeline->create_publisher<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(2));
  auto image_sub = answer_every_frame(pipeline, projector_pub);
  mpar_test::Inbox<nav_msgs::msg::Odometry> odom;
  mpar_test::Inbox<sensor_msgs::msg::Imu> imu;
  mpar_test::Inbox<tf2_msgs::msg::TFMessage> tf_static;
  mpar_test::Inbox<mpar_msgs::msg::ProjectorShown> shown;
  auto odom_sub = pipeline->create_subscription<nav_msgs::msg::Odometry>("odom", rt::QoS().keep_last(100),
                                                                         [&](const auto& m) { odom.push(m); });
  auto imu_sub = pipeline->create_subscription<sensor_msgs::msg::Imu>("imu", rt::QoS().keep_last(200),
                                                                      [&](const auto& m) { imu.push(m); });
  auto tf_sub = pipeline->create_subscription<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local(),
                                                                        [&](const auto& m) { tf_static.push(m); });
  auto shown_sub = pipeline->create_subscription<mpar_msgs::msg::ProjectorShown>(
      "ground_truth/projector/shown", rt::QoS().keep_last(50), [&](const auto& m) { shown.push(m); });
  rt::load_component_library("mpar::sim_rig::SimRigComponent");
  rt::NodeOptions o;
  o.name = "sim_rig";
  o.namespace_ = ns;
  o.parameter_overrides = {{"mode", "lockstep"},       {"rate_hz", "30.0"},
                           {"publish_depth", "false"}, {"wait_for_subscribers", "1"},
                           {"max_steps", "11"},        {"rig_file", "params/sim_rig_motion.yaml"}};
  auto sim = rt::make_component("mpar::sim_rig::SimRigComponent", o);
  rt::Executor executor(2);
  executor.add_node(pipeline);
  executor.add_node(sim);
  executor.start();
  // Stamps k / rate_hz for k >= 1 up to 10 / 30 s: 33 odometry and 66 IMU samples.
  ASSERT_TRUE(odom.wait_for(33, 60s)) << odom.size();
  ASSERT_TRUE(imu.wait_for(66, 60s)) << imu.size();
  ASSERT_TRUE(tf_static.wait_for(1, 10s));
  ASSERT_TRUE(shown.wait_for(5, 30s)) << shown.size();
  executor.stop();
  const auto o_got = odom.snapshot();
  const auto i_got = imu.snapshot();
  EXPECT_EQ(o_got.size(), 33u);
  EXPECT_EQ(i_got.size(), 66u);
  for (std::size_t k = 0; k < o_got.size(); ++k) {
    EXPECT_EQ(ns_of(o_got[k]->header().stamp()), std::llround(static_cast<double>(k + 1) / 100.0 * 1e9)) << k;
    EXPECT_EQ(o_got[k]->header().frame_id(), "odom");
    EXPECT_EQ(o_got[k]->child_frame_id(), "base_link");
  }
  for (std::size_t k = 0; k < i_got.size(); ++k) {
    EXPECT_EQ(ns_of(i_got[k]->header().stamp()), std::llround(static_cast<double>(k + 1) / 200.0 * 1e9)) << k;
    EXPECT_EQ(i_got[k]->header().frame_id(), "base_link");
  }
  // At rest at the start, gravity along base +z (specific force), 9.81 m/s^2 within noise and bias.
  EXPECT_NEAR(i_got[0]->linear_acceleration().z(), 9.81, 0.3);
  bool base_found = false;
  for (const auto& t : tf_static.snapshot().back()->transforms()) {
    if (t.header().frame_id() != "base_link") continue;
    base_found = true;
    EXPECT_EQ(t.child_frame_id(), "camera_optical_frame");
    EXPECT_NEAR(t.transform().translation().y(), 0.2, 1e-12);
    EXPECT_NEAR(t.transform().translation().z(), 1.3, 1e-12);
  }
  EXPECT_TRUE(base_found);
  for (const auto& m : shown.snapshot()) EXPECT_EQ(m->phase(), "lateral_0.25");
}

// Real time: sim time runs with the wall clock from the first frame (stamp = its mid-exposure,
// exposure 0 here, so the first stamp is sim time 0); an answer counts as published when it
// arrives, after the frame it answers, and is latched at the next 60 Hz boundary of sim time.
TEST(SimRigNode, RealTimeShownIntervalsFollowArrivalAndRefresh) {
  ASSERT_TRUE(kShareDirSet);
  const std::string ns = "/sim_rt_shown";
  rt::NodeOptions lo;
  lo.name = "pipeline";
  lo.namespace_ = ns;
  auto pipeline = std::make_shared<rt::Node>(lo);
  auto projector_pub = pipeline->create_publisher<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(2));
  mpar_test::Inbox<sensor_msgs::msg::Image> images;
  auto image_sub = pipeline->create_subscription<sensor_msgs::msg::Image>(
      "camera/image_raw", rt::QoS().keep_last(5), [&](const std::shared_ptr<const sensor_msgs::msg::Image>& m) {
        images.push(m);
        auto out = std::make_unique<sensor_msgs::msg::Image>();
        out->header().stamp(m->header().stamp());
        out->width(1920);
        out->height(1080);
        out->encoding("bgr8");
        out->step(1920 * 3);
        out->data().assign(static_cast<std::size_t>(1920 * 1080 * 3), std::uint8_t{90});
        projector_pub->publish(std::move(out));
      });
  mpar_test::Inbox<mpar_msgs::msg::ProjectorShown> shown;
  auto shown_sub = pipeline->create_subscription<mpar_msgs::msg::ProjectorShown>(
      "ground_truth/projector/shown", rt::QoS().keep_last(50), [&](const auto& m) { shown.push(m); });
  rt::load_component_library("mpar::sim_rig::SimRigComponent");
  rt::NodeOptions o;
  o.name = "sim_rig";
  o.namespace_ = ns;
  o.parameter_overrides = {
      {"rate_hz", "10.0"}, {"publish_depth", "false"}, {"wait_for_subscribers", "1"}, {"max_steps", "12"}};
  auto sim = rt::make_component("mpar::sim_rig::SimRigComponent", o);
  rt::Executor executor(2);
  executor.add_node(pipeline);
  executor.add_node(sim);
  executor.start();
  ASSERT_TRUE(shown.wait_for(8, 30s)) << shown.size();
  executor.stop();
  const std::int64_t start_ns = ns_of(images.snapshot().front()->header().stamp());
  const auto got = shown.snapshot();
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& m = *got[i];
    const double after_stamp_s = static_cast<double>(ns_of(m.published()) - ns_of(m.header().stamp())) * 1e-9;
    const double wait_s = static_cast<double>(ns_of(m.shown_from()) - ns_of(m.published())) * 1e-9;
    const double refreshes = static_cast<double>(ns_of(m.shown_from()) - start_ns) * 1e-9 * 60.0;
    // The answer arrives after the render it answers: measured 120..180 ms at load ~5 (concurrent
    // builds), 380..450 ms for the first frame (it compiles the shaders, so it is not bounded); 1 s
    // only catches a wrong clock.
    EXPECT_GT(after_stamp_s, 0.0) << i;
    if (i > 0) {
      EXPECT_LT(after_stamp_s, 1.0) << i;
    }
    EXPECT_GE(wait_s, 0.0) << i;
    EXPECT_LE(wait_s, 1.0 / 60.0 + 1e-9) << i;
    EXPECT_NEAR(refreshes, std::round(refreshes), 1e-6) << i;  // nanosecond rounding of the stamps
    if (i + 1 < got.size()) {
      EXPECT_EQ(ns_of(m.shown_until()), ns_of(got[i + 1]->shown_from())) << i;
    }
    if (i == 0) std::printf("real time: answer published %.1f ms after the stamp\n", 1e3 * after_stamp_s);
  }
}

}  // namespace
