// SPDX-License-Identifier: Apache-2.0
// The icp_tracker node composed in-process: while not tracking, a depth cloud waits for the tag
// status of its own frame (so initialisation does not depend on whether the cloud or the
// detector's answer arrives first); a cloud whose tag status never comes is answered when the
// next cloud arrives or, for the last cloud of a stream, by the node's timer at max_hold_s; and
// without the camera -> projector calibration the depth camera is still tracked (hand-made
// clouds of the corner's three planes), the projector pose added once tf_static brings it.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <random>

#include <opencv2/core.hpp>

#include <mpar_test/inbox.hpp>

#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/point_cloud.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionStatus.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/pose_outputs.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/testing/readme_parameters.hpp>

#include "icp_tracker_node_settings.hpp"

using namespace mpar;
using namespace std::chrono_literals;

namespace {

// The build's share directory: params/ and the component index (to load projection_render).
const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1) == 0; }();

constexpr std::int64_t kSecond = 1000000000;
namespace State = mpar_msgs::msg::TrackingStatus_Constants;
const std::string kWaiting = "waiting for a tag pose";

geometry_msgs::msg::TransformStamped stamped(const std::string& parent, const std::string& child,
                                             const Eigen::Isometry3d& T) {
  geometry_msgs::msg::TransformStamped t;
  t.header().frame_id(parent);
  t.child_frame_id(child);
  t.transform(conv::to_transform_msg(T));
  return t;
}

class IcpTrackerNode : public ::testing::Test {
 protected:
  // `max_hold_s`: how long a cloud may wait for its tag status (generous unless the deadline is
  // what is tested, so that the result does not depend on this machine's speed).
  void start(double max_hold_s = 10.0, bool with_projector = true, bool with_projection = false) {
    ASSERT_TRUE(kShareDirSet);
    const std::string ns = "/icp_node_test_" + std::to_string(::getpid()) + "_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    rt::NodeOptions o;
    o.name = "probe";
    o.namespace_ = ns;
    probe_ = std::make_shared<rt::Node>(o);
    tf_static_ =
        probe_->create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local().keep_last(10));
    tag_ = probe_->create_publisher<mpar_msgs::msg::TrackingStatus>("tag/pose/tracking", rt::QoS().keep_last(10));
    clouds_ = probe_->create_publisher<sensor_msgs::msg::PointCloud2>("camera/depth/points", rt::QoS::sensor_data());
    status_sub_ = probe_->create_subscription<mpar_msgs::msg::TrackingStatus>(
        "pose/tracking", rt::QoS().keep_last(100), [this](const auto& m) { statuses_.push(m); });
    tf2_msgs::msg::TFMessage calibration;
    T_camera_depth_.translation() = Eigen::Vector3d(-0.032, 0.0, 0.0);
    calibration.transforms().push_back(stamped("camera_optical_frame", "depth_optical_frame", T_camera_depth_));
    if (with_projector) {
      calibration.transforms().push_back(
          stamped("camera_optical_frame", "projector_optical_frame", T_camera_projector_));
    }
    tf_static_->publish(calibration);

    rt::NodeOptions io;
    io.name = "icp_tracker";
    io.namespace_ = ns;
    io.parameter_overrides = {{"bim_file", "params/bim_corner.yaml"}, {"max_hold_s", std::to_string(max_hold_s)}};
    icp_ = rt::make_component("mpar::icp::IcpTrackerComponent", io);
    executor_.add_node(probe_);
    executor_.add_node(icp_);
    if (with_projection) {
      // The non-planar projection generator, loaded by class name (no link dependency).
      projection_sub_ = probe_->create_subscription<mpar_msgs::msg::ProjectionStatus>(
          "projection/status", rt::QoS().keep_last(100), [this](const auto& m) { projections_.push(m); });
      rt::NodeOptions jo;
      jo.name = "projection_render";
      jo.namespace_ = ns;
      jo.parameter_overrides = {{"bim_file", "params/bim_corner.yaml"},
                                {"projector_info_file", "params/calibration/projector.yaml"},
                                {"textured_render_scale", "0.25"},
                                {"max_pose_age_s", "5.0"}};
      projection_ = rt::make_component("mpar::projection_render::ProjectionRenderComponent", jo);
      executor_.add_node(projection_);
    }
    executor_.start();
    if (with_projection) {
      ASSERT_TRUE(projection_sub_->wait_for_publishers(1, 10s));
    }
    ASSERT_TRUE(clouds_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(tag_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(status_sub_->wait_for_publishers(1, 10s));
    // The calibration is latched: frames answered "waiting for the rig calibration" until it is in.
    for (std::int64_t t = 1; t <= 50; ++t) {
      publish_tag(t * kSecond / 100, false);
      publish_cloud(t * kSecond / 100);
      ASSERT_TRUE(statuses_.wait_for(static_cast<std::size_t>(t), 10s)) << "no answer to calibration probe " << t;
      if (statuses_.snapshot().back()->reason().find(kWaiting) != std::string::npos) return;
    }
    FAIL() << "the tracker never got the calibration: " << statuses_.snapshot().back()->reason();
  }

  void TearDown() override { executor_.stop(); }

  void publish_cloud(std::int64_t stamp_ns) {
    // Points 1-2 m in front of the depth camera: not the corner model, so an initialisation
    // from a tag pose runs and fails, which tells it apart from "waiting for a tag pose".
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> xy(-0.5f, 0.5f), z(1.0f, 2.0f);
    cv::Mat xyz(20, 50, CV_32FC3);
    for (auto it = xyz.begin<cv::Vec3f>(); it != xyz.end<cv::Vec3f>(); ++it) *it = cv::Vec3f(xy(rng), xy(rng), z(rng));
    auto m = conv::to_cloud_msg(xyz);
    m->header().stamp(rt::Time{stamp_ns}.to_msg());
    m->header().frame_id("depth_optical_frame");
    clouds_->publish(std::move(m));
  }

  void publish_tag(std::int64_t stamp_ns, bool ok,
                   const Eigen::Isometry3d& T_world_camera = Eigen::Isometry3d::Identity()) {
    mpar_msgs::msg::TrackingStatus s;
    s.header().stamp(rt::Time{stamp_ns}.to_msg());
    s.state(ok ? State::STATE_OK : State::STATE_LOST);
    s.world_camera(conv::to_pose_msg(T_world_camera));
    tag_->publish(s);
  }

  // The corner of params/scene_corner.yaml written by hand: random points on the floor (z = 0),
  // wall_a (y = 0) and wall_b (x = 0), 1.5 m x 1.2 m, away from the boxes and cylinders on the
  // floor, seen by the depth camera at T_world_camera * T_camera_depth; 1 mm noise, fixed seed.
  void publish_corner_cloud(std::int64_t stamp_ns, const Eigen::Isometry3d& T_world_camera) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> along(0.05, 1.45), up(0.05, 1.15);
    std::normal_distribution<double> noise(0.0, 0.001);
    const Eigen::Isometry3d T_depth_world = (T_world_camera * T_camera_depth_).inverse();
    cv::Mat xyz(60, 100, CV_32FC3);
    int k = 0;
    for (auto it = xyz.begin<cv::Vec3f>(); it != xyz.end<cv::Vec3f>(); ++it, ++k) {
      Eigen::Vector3d p;
      switch (k % 3) {
        case 0:
          do p = Eigen::Vector3d(along(rng), along(rng), 0.0);
          while ((p.head<2>() - Eigen::Vector2d(0.35, 0.45)).norm() < 0.3 ||
                 (p.head<2>() - Eigen::Vector2d(0.75, 0.3)).norm() < 0.2 ||
                 (p.head<2>() - Eigen::Vector2d(0.3, 0.85)).norm() < 0.15 ||
                 (p.head<2>() - Eigen::Vector2d(0.9, 0.7)).norm() < 0.18);
          break;
        case 1: p = Eigen::Vector3d(along(rng), 0.0, up(rng)); break;
        default: p = Eigen::Vector3d(0.0, along(rng), up(rng)); break;
      }
      const Eigen::Vector3d q = T_depth_world * p + Eigen::Vector3d(0, 0, noise(rng));
      *it = cv::Vec3f(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
    }
    auto m = conv::to_cloud_msg(xyz);
    m->header().stamp(rt::Time{stamp_ns}.to_msg());
    m->header().frame_id("depth_optical_frame");
    clouds_->publish(std::move(m));
  }

  // A camera 1.4 m out in the corner's diagonal, 1.1 m up, looking at (0.4, 0.4, 0.3).
  static Eigen::Isometry3d corner_view(double dx_m) {
    const Eigen::Vector3d position(1.4 + dx_m, 1.4, 1.1), target(0.4, 0.4, 0.3);
    const Eigen::Vector3d z = (target - position).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear().col(0) = x;
    T.linear().col(1) = z.cross(x);
    T.linear().col(2) = z;
    T.translation() = position;
    return T;
  }

  std::shared_ptr<const mpar_msgs::msg::TrackingStatus> last() { return statuses_.snapshot().back(); }

  Eigen::Isometry3d T_camera_depth_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_camera_projector_ = Eigen::Isometry3d(Eigen::Translation3d(0.1, -0.05, 0.0));
  rt::Executor executor_{2};
  std::shared_ptr<rt::Node> probe_, icp_, projection_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectionStatus>> projection_sub_;
  mpar_test::Inbox<mpar_msgs::msg::ProjectionStatus> projections_;
  std::shared_ptr<rt::Publisher<tf2_msgs::msg::TFMessage>> tf_static_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::TrackingStatus>> tag_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::PointCloud2>> clouds_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>> status_sub_;
  mpar_test::Inbox<mpar_msgs::msg::TrackingStatus> statuses_;
};

TEST_F(IcpTrackerNode, ACloudBeforeItsTagStatusWaitsAndUsesThatFramesTagPose) {
  ASSERT_NO_FATAL_FAILURE(start());
  const std::size_t before = statuses_.size();
  publish_cloud(2 * kSecond);
  publish_tag(2 * kSecond, true);
  ASSERT_TRUE(statuses_.wait_for(before + 1, 10s));
  const auto s = last();
  EXPECT_EQ(rt::Time::from_msg(s->header().stamp()).ns, 2 * kSecond);
  // The tag pose of its own frame was used, whichever came first: the registration ran (and
  // failed on these points); a tracker that took the older "lost" status would say "waiting".
  EXPECT_EQ(s->reason().find(kWaiting), std::string::npos) << s->reason();
  EXPECT_NE(s->reason().find("initialisation"), std::string::npos) << s->reason();
}

TEST_F(IcpTrackerNode, ACloudWhoseTagStatusNeverComesIsAnsweredByTheNextCloud) {
  ASSERT_NO_FATAL_FAILURE(start());
  const std::size_t before = statuses_.size();
  publish_cloud(3 * kSecond);
  publish_cloud(3 * kSecond + kSecond / 5);
  ASSERT_TRUE(statuses_.wait_for(before + 1, 10s));
  const auto s = last();
  EXPECT_EQ(rt::Time::from_msg(s->header().stamp()).ns, 3 * kSecond);
  EXPECT_EQ(s->state(), State::STATE_LOST);
  EXPECT_NE(s->reason().find(kWaiting), std::string::npos) << s->reason();
  EXPECT_NE(s->reason().find("the next cloud came first"), std::string::npos) << s->reason();
  // The second cloud waits in turn; a "lost" tag status for its frame answers it.
  publish_tag(3 * kSecond + kSecond / 5, false);
  ASSERT_TRUE(statuses_.wait_for(before + 2, 10s));
  EXPECT_EQ(rt::Time::from_msg(last()->header().stamp()).ns, 3 * kSecond + kSecond / 5);
  EXPECT_NE(last()->reason().find(kWaiting), std::string::npos) << last()->reason();
}

TEST_F(IcpTrackerNode, TheLastCloudOfAStreamIsAnsweredAtItsDeadline) {
  ASSERT_NO_FATAL_FAILURE(start(0.3));
  const std::size_t before = statuses_.size();
  const auto sent = std::chrono::steady_clock::now();
  publish_cloud(4 * kSecond);  // no tag status and no further cloud follow
  ASSERT_TRUE(statuses_.wait_for(before + 1, 10s)) << "never answered";
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  const auto s = last();
  EXPECT_EQ(rt::Time::from_msg(s->header().stamp()).ns, 4 * kSecond);
  EXPECT_EQ(s->state(), State::STATE_LOST);
  EXPECT_NE(s->reason().find("no tag status of this frame within max_hold_s"), std::string::npos) << s->reason();
  // Held for its tag status, then answered by the timer: not before the deadline, and soon after.
  EXPECT_GE(waited_s, 0.3);
  EXPECT_LT(waited_s, 5.0);
  std::printf("the last cloud was answered %.3f s after it was sent (max_hold_s 0.3)\n", waited_s);
}

TEST_F(IcpTrackerNode, TracksTheDepthCameraWithoutTheProjectorCalibration) {
  ASSERT_NO_FATAL_FAILURE(start(10.0, /*with_projector=*/false, /*with_projection=*/true));
  const Eigen::Isometry3d truth = corner_view(0.0);
  std::size_t n = statuses_.size();
  // Stamped now: the projection's fail-safe compares pose stamps with its clock.
  const std::int64_t t0 = probe_->now().ns;
  publish_tag(t0, true, truth);
  publish_corner_cloud(t0, truth);
  ASSERT_TRUE(statuses_.wait_for(++n, 20s));
  auto s = last();
  ASSERT_EQ(s->state(), State::STATE_OK) << s->reason();
  // The registration's point-to-plane RMSE: the clouds' 1 mm noise along z of the depth camera
  // (measured 0.54 mm; a tag pose would carry 0).
  std::printf("registration_rmse_m %.3f mm\n", s->registration_rmse_m() * 1e3);
  EXPECT_GT(s->registration_rmse_m(), 0.0);
  EXPECT_LT(s->registration_rmse_m(), 1.6e-3);
  // Measured 0.03 mm on both frames (1 mm point noise, 6000 points).
  EXPECT_LT((conv::from_pose_msg(s->world_camera()).translation() - truth.translation()).norm(), 0.1e-3);
  EXPECT_FALSE(node_common::has_projector_pose(s->world_projector()));
  EXPECT_NE(s->reason().find("camera pose only"), std::string::npos) << s->reason();
  // projection_render has no projector pose: that frame is dark.
  std::shared_ptr<const mpar_msgs::msg::ProjectionStatus> dark;
  for (std::size_t i = 0; i < 200 && !dark; ++i) {
    ASSERT_TRUE(projections_.wait_for(i + 1, 20s)) << "frame " << t0 << " not rendered";
    const auto p = projections_.snapshot()[i];
    if (rt::Time::from_msg(p->header().stamp()).ns == t0) dark = p;
  }
  ASSERT_TRUE(dark);
  EXPECT_FALSE(dark->projecting());
  EXPECT_NE(dark->reason().find("invalid projector pose"), std::string::npos) << dark->reason();
  // Tracked from the previous pose on the next frame (1 cm along x), still camera only.
  const Eigen::Isometry3d moved = corner_view(0.01);
  publish_corner_cloud(t0 + kSecond / 30, moved);
  ASSERT_TRUE(statuses_.wait_for(++n, 20s));
  s = last();
  ASSERT_EQ(s->state(), State::STATE_OK) << s->reason();
  const double error_m = (conv::from_pose_msg(s->world_camera()).translation() - moved.translation()).norm();
  std::printf("tracked without the projector calibration: camera position error %.2f mm\n", error_m * 1e3);
  EXPECT_LT(error_m, 0.1e-3);
  EXPECT_FALSE(node_common::has_projector_pose(s->world_projector()));

  // The projector calibration comes: from some frame on, the projector pose is there too.
  tf2_msgs::msg::TFMessage calibration;
  calibration.transforms().push_back(stamped("camera_optical_frame", "depth_optical_frame", T_camera_depth_));
  calibration.transforms().push_back(stamped("camera_optical_frame", "projector_optical_frame", T_camera_projector_));
  tf_static_->publish(calibration);
  std::shared_ptr<const mpar_msgs::msg::TrackingStatus> both;
  std::int64_t stamp = 0;
  for (int frame = 2; frame < 40 && !both; ++frame) {
    stamp = probe_->now().ns;
    publish_corner_cloud(stamp, moved);
    ASSERT_TRUE(statuses_.wait_for(++n, 20s));
    if (node_common::has_projector_pose(last()->world_projector())) both = last();
  }
  ASSERT_TRUE(both) << "tf_static with the projector never taken";
  EXPECT_EQ(both->state(), State::STATE_OK) << both->reason();
  EXPECT_TRUE(both->reason().empty()) << both->reason();
  const Eigen::Isometry3d T_world_camera = conv::from_pose_msg(both->world_camera());
  EXPECT_LT(
      (conv::from_pose_msg(both->world_projector()).matrix() - (T_world_camera * T_camera_projector_).matrix()).norm(),
      1e-6);
  // ... and the frame with both poses is projected.
  bool lit = false;
  for (int i = 0; i < 200 && !lit; ++i) {
    ASSERT_TRUE(projections_.wait_for(static_cast<std::size_t>(i + 1), 20s));
    const auto p = projections_.snapshot()[static_cast<std::size_t>(i)];
    lit = rt::Time::from_msg(p->header().stamp()).ns == stamp && p->projecting();
  }
  EXPECT_TRUE(lit) << "the frame with both poses was not projected";
}

TEST_F(IcpTrackerNode, ALiveGateChangeAppliesFromTheNextCloud) {
  ASSERT_NO_FATAL_FAILURE(start());
  const Eigen::Isometry3d truth = corner_view(0.0);
  std::size_t n = statuses_.size();
  publish_tag(5 * kSecond, true, truth);
  publish_corner_cloud(5 * kSecond, truth);
  ASSERT_TRUE(statuses_.wait_for(++n, 20s));
  ASSERT_EQ(last()->state(), State::STATE_OK) << last()->reason();
  // Restart-only: the target was built for it.
  EXPECT_FALSE(icp_->try_set_parameter("tracking.method", std::string("gicp")).successful);
  // A tracking RMSE bound below the clouds' noise (RMSE measured 0.54 mm): the next frame fails it.
  const auto r = icp_->try_set_parameter("tracking.max_rmse_m", 1e-4);
  ASSERT_TRUE(r.successful) << r.reason;
  publish_corner_cloud(5 * kSecond + kSecond / 30, corner_view(0.01));
  ASSERT_TRUE(statuses_.wait_for(++n, 20s));
  EXPECT_EQ(last()->state(), State::STATE_LOST) << last()->reason();
  EXPECT_GT(last()->registration_rmse_m(), 1e-4);  // the failed registration's RMSE is still reported
}

TEST(IcpTrackerNodeParameters, ReadmeTableIsTheNodeTable) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "icp_tracker_node",
                                                        params::markdown_table(icp::icp_node_parameters())));
}

}  // namespace
