// SPDX-License-Identifier: Apache-2.0
// The projection node's prediction to photon time with bad robot inputs (issue 15): a
// projection_planar node composed in-process with prediction.mode odometry, fed by hand on sim
// time: /clock, tf_static base_link -> camera, odom and pose/tracking at 30 Hz stamped
// 40 ms in the past (vision arrives late), for a camera moving at 0.5 m/s along the wall. Checks
// what each frame was made for (projection/frame_timing) against the true motion at its photon
// time, and that odometry on another clock and odometry that jumps fall back to vision, and a
// lost pose goes dark until the predictor has vision again.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <optional>

#include <mpar_test/inbox.hpp>

#include <mpar/conversions/geometry.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorFrameTiming.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/nav_msgs/Odometry.hpp>
#include <mpar/msgs/rosgraph_msgs/Clock.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

namespace C = mpar_msgs::msg::TrackingStatus_Constants;
namespace T = mpar_msgs::msg::ProjectorFrameTiming_Constants;

const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1) == 0; }();
constexpr double kSpeed_mps = 0.5;
constexpr double kVisionDelay_s = 0.040;
constexpr double kCameraPeriod_s = 1.0 / 30.0;
// One odometry sample per camera frame: the node takes one sample per subscription and executor
// round, and this test publishes a frame's inputs back to back (a robot's 100 Hz stream is spread
// over the frame period).
constexpr double kOdomPeriod_s = kCameraPeriod_s;

// Frontal to the wall at 1.2 m (optical z = world -z), moving along world x.
Eigen::Isometry3d T_world_camera(double t_s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  T.translation() = Eigen::Vector3d(kSpeed_mps * t_s - 0.4, 0.0, 1.2);
  return T;
}

Eigen::Isometry3d T_camera_projector() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.015, 0.10, 0.01);
  return T;
}

// base_link (x forward, z up) carries the camera looking to its left.
Eigen::Isometry3d T_base_camera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.0, 0.2, 1.3);
  return T;
}

Eigen::Isometry3d T_world_base(double t_s) { return T_world_camera(t_s) * T_base_camera().inverse(); }

builtin_interfaces::msg::Time stamp_of(double t_s) {
  return rt::Time{static_cast<std::int64_t>(std::llround(t_s * 1e9))}.to_msg();
}

class PredictionNode : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(kShareDirSet);
    const std::string ns = "/prediction_node_test_" + std::to_string(::getpid());
    rt::NodeOptions o;
    o.name = "probe";
    o.namespace_ = ns;
    probe_ = std::make_shared<rt::Node>(o);
    clock_ = probe_->create_publisher<rosgraph_msgs::msg::Clock>("/clock", rt::QoS().keep_last(10));
    tf_static_ = probe_->create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local());
    odom_ = probe_->create_publisher<nav_msgs::msg::Odometry>("odom", rt::QoS().keep_last(50));
    pose_ = probe_->create_publisher<mpar_msgs::msg::TrackingStatus>("pose/tracking", rt::QoS().keep_last(10));
    timing_sub_ = probe_->create_subscription<mpar_msgs::msg::ProjectorFrameTiming>(
        "projection/frame_timing", rt::QoS().keep_last(100), [this](const auto& m) { timings_.push(m); });
    rt::NodeOptions no;
    no.name = "projection_planar";
    no.namespace_ = ns;
    no.parameter_overrides = {{"use_sim_time", "true"},
                              {"projector_info_file", "params/calibration/projector.yaml"},
                              {"prediction.mode", "odometry"},
                              {"prediction.publish_to_photon_s", "0.03"}};
    node_ = rt::make_component("mpar::projection_planar::ProjectionPlanarComponent", no);
    executor_.emplace(1);  // one thread: each message is handled before the next
    executor_->add_node(probe_);
    executor_->add_node(node_);
    executor_->start();
    ASSERT_TRUE(odom_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(pose_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(tf_static_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(timing_sub_->wait_for_publishers(1, 10s));
    tf2_msgs::msg::TFMessage tf;
    geometry_msgs::msg::TransformStamped t;
    t.header().frame_id("base_link");
    t.child_frame_id("camera_optical_frame");
    t.transform(conv::to_transform_msg(T_base_camera()));
    tf.transforms().push_back(t);
    tf_static_->publish(tf);
  }

  void TearDown() override {
    executor_.reset();
    node_.reset();
    probe_.reset();
  }

  // Odometry of the true motion from the last sample to t (odom = the base's pose at t = 0),
  // stamped `clock_offset_s` off and displaced by `jump_m` along x from `jump_from_s` on.
  void publish_odometry_until(double t_s) {
    while (next_odom_s_ <= t_s + 1e-9) {
      nav_msgs::msg::Odometry m;
      m.header().stamp(stamp_of(next_odom_s_ + clock_offset_s_));
      m.header().frame_id("odom");
      m.child_frame_id("base_link");
      Eigen::Isometry3d T_odom_base = T_world_base(0.0).inverse() * T_world_base(next_odom_s_);
      if (next_odom_s_ >= jump_from_s_) T_odom_base.translation().x() += jump_m_;
      m.pose().pose(conv::to_pose_msg(T_odom_base));
      const Eigen::Vector3d v_base =
          T_world_base(next_odom_s_).linear().transpose() * Eigen::Vector3d(kSpeed_mps, 0, 0);
      m.twist().twist().linear().x(v_base.x());
      m.twist().twist().linear().y(v_base.y());
      m.twist().twist().linear().z(v_base.z());
      odom_->publish(m);
      next_odom_s_ += kOdomPeriod_s;
    }
  }

  // One camera period: odometry and /clock up to t, then the pose measured 40 ms ago; returns
  // the timing of the frame the node drew for it.
  std::shared_ptr<const mpar_msgs::msg::ProjectorFrameTiming> step(double t_s, std::uint8_t state = C::STATE_OK) {
    publish_odometry_until(t_s);
    rosgraph_msgs::msg::Clock c;
    c.clock(stamp_of(t_s));
    clock_->publish(c);
    mpar_msgs::msg::TrackingStatus p;
    p.header().stamp(stamp_of(t_s - kVisionDelay_s));
    p.header().frame_id("world");
    p.state(state);
    p.world_camera(conv::to_pose_msg(T_world_camera(t_s - kVisionDelay_s)));
    p.world_projector(conv::to_pose_msg(T_world_camera(t_s - kVisionDelay_s) * T_camera_projector()));
    const std::size_t before = timings_.size();
    pose_->publish(p);
    if (!timings_.wait_for(before + 1, 10s)) return nullptr;
    return timings_.snapshot().back();
  }

  // |predicted - true| of the projector position at the frame's photon time, m.
  static double error_m(const mpar_msgs::msg::ProjectorFrameTiming& m) {
    const double t = rt::Time::from_msg(m.photon_time()).seconds();
    const Eigen::Isometry3d truth = T_world_camera(t) * T_camera_projector();
    return (conv::from_pose_msg(m.world_projector()).translation() - truth.translation()).norm();
  }

  std::shared_ptr<rt::Node> probe_, node_;
  std::optional<rt::Executor> executor_;
  std::shared_ptr<rt::Publisher<rosgraph_msgs::msg::Clock>> clock_;
  std::shared_ptr<rt::Publisher<tf2_msgs::msg::TFMessage>> tf_static_;
  std::shared_ptr<rt::Publisher<nav_msgs::msg::Odometry>> odom_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::TrackingStatus>> pose_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectorFrameTiming>> timing_sub_;
  mpar_test::Inbox<mpar_msgs::msg::ProjectorFrameTiming> timings_;
  double next_odom_s_ = 1.0 - kCameraPeriod_s;  // no backlog at the first frame
  double clock_offset_s_ = 0.0;
  double jump_from_s_ = 1e9;
  double jump_m_ = 0.0;
};

TEST_F(PredictionNode, PredictsToPhotonTimeAndFallsBackOnBadOdometry) {
  double t = 1.0;
  // Warm-up: the predictor needs a few vision poses; until then no content (dark, not a guess).
  auto first = step(t);
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->content());
  for (int k = 0; k < 10; ++k) step(t += kCameraPeriod_s);

  // Good odometry: fused, predicted to the photon time (stamp + 40 ms + 30 ms + half a frame).
  double worst_m = 0.0;
  for (int k = 0; k < 30; ++k) {
    auto m = step(t += kCameraPeriod_s);
    ASSERT_TRUE(m);
    EXPECT_TRUE(m->content());
    EXPECT_EQ(m->source(), T::SOURCE_ODOMETRY);
    const double photon_after_stamp_s =
        rt::Time::from_msg(m->photon_time()).seconds() - rt::Time::from_msg(m->header().stamp()).seconds();
    EXPECT_NEAR(photon_after_stamp_s, kVisionDelay_s + 0.03 + kCameraPeriod_s / 2, 1e-3);
    worst_m = std::max(worst_m, error_m(*m));
  }
  std::printf("odometry fused: worst position error at photon time %.3f mm\n", worst_m * 1e3);
  // Measured 0.000 mm (exact odometry of a constant velocity); 0.5 mm is 1 ms of photon time at 0.5 m/s.
  EXPECT_LT(worst_m, 0.5e-3);

  // Odometry on another clock (100 s ahead): refused; vision alone answers.
  clock_offset_s_ = 100.0;
  int vision = 0;
  worst_m = 0.0;
  for (int k = 0; k < 20; ++k) {
    auto m = step(t += kCameraPeriod_s);
    ASSERT_TRUE(m);
    if (k >= 5) {
      EXPECT_EQ(m->source(), T::SOURCE_VISION) << "frame " << k;
      EXPECT_TRUE(m->content());
      worst_m = std::max(worst_m, error_m(*m));
      ++vision;
    }
  }
  EXPECT_EQ(vision, 15);
  std::printf("odometry on another clock: vision only, worst error %.3f mm\n", worst_m * 1e3);
  // Measured 0.000 mm (the constant-velocity model is exact here); no prediction would be 43 mm off.
  EXPECT_LT(worst_m, 2e-3);

  // Back on the clock, then a 0.5 m jump: never 0.5 m off; fused again after re-anchoring.
  clock_offset_s_ = 0.0;
  next_odom_s_ = t - kCameraPeriod_s;
  for (int k = 0; k < 10; ++k) step(t += kCameraPeriod_s);
  jump_from_s_ = t + 0.015;
  jump_m_ = 0.5;
  worst_m = 0.0;
  std::uint8_t last_source = T::SOURCE_NONE;
  for (int k = 0; k < 20; ++k) {
    auto m = step(t += kCameraPeriod_s);
    ASSERT_TRUE(m);
    if (m->content()) worst_m = std::max(worst_m, error_m(*m));
    last_source = m->source();
  }
  std::printf("odometry jump of 0.5 m: worst error %.3f mm\n", worst_m * 1e3);
  // Measured 0.000 mm: the jumped segment is re-anchored by the next vision pose, never used raw.
  EXPECT_LT(worst_m, 2e-3);
  EXPECT_EQ(last_source, T::SOURCE_ODOMETRY);

  // Tracking lost: dark at once, and until the predictor has vision again.
  auto lost = step(t += kCameraPeriod_s, C::STATE_LOST);
  ASSERT_TRUE(lost);
  EXPECT_FALSE(lost->content());
  auto again = step(t += kCameraPeriod_s);
  ASSERT_TRUE(again);
  EXPECT_FALSE(again->content());
}

}  // namespace
