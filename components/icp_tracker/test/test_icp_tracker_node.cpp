// The icp_tracker node composed in-process: while not tracking, a depth cloud waits for the tag
// status of its own frame (so initialisation does not depend on whether the cloud or the
// detector's answer arrives first), and a cloud whose tag status never comes is answered when the
// next cloud arrives.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <random>

#include <opencv2/core.hpp>

#include <mpar_test/inbox.hpp>

#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/point_cloud.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SOURCE_DIR, 1) == 0; }();

constexpr std::int64_t kSecond = 1000000000;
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
  void SetUp() override {
    ASSERT_TRUE(kShareDirSet);
    const std::string ns = "/icp_node_test_" + std::to_string(::getpid()) + "_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    rt::NodeOptions o;
    o.name = "probe";
    o.namespace_ = ns;
    probe_ = std::make_shared<rt::Node>(o);
    tf_static_ = probe_->create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local().keep_last(10));
    tag_ = probe_->create_publisher<mpar_msgs::msg::TrackingStatus>("tag/pose/tracking", rt::QoS().keep_last(10));
    clouds_ = probe_->create_publisher<sensor_msgs::msg::PointCloud2>("camera/depth/points", rt::QoS::sensor_data());
    status_sub_ = probe_->create_subscription<mpar_msgs::msg::TrackingStatus>(
        "pose/tracking", rt::QoS().keep_last(100), [this](const auto& m) { statuses_.push(m); });
    tf2_msgs::msg::TFMessage calibration;
    Eigen::Isometry3d T_camera_depth = Eigen::Isometry3d::Identity();
    T_camera_depth.translation() = Eigen::Vector3d(-0.032, 0.0, 0.0);
    calibration.transforms().push_back(stamped("camera_optical_frame", "depth_optical_frame", T_camera_depth));
    calibration.transforms().push_back(stamped("camera_optical_frame", "projector_optical_frame", Eigen::Isometry3d::Identity()));
    tf_static_->publish(calibration);

    rt::NodeOptions io;
    io.name = "icp_tracker";
    io.namespace_ = ns;
    io.parameter_overrides = {{"bim_file", "params/bim_corner.yaml"}};
    icp_ = rt::make_component("mpar::icp::IcpTrackerComponent", io);
    executor_.add_node(probe_);
    executor_.add_node(icp_);
    executor_.start();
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

  void publish_tag(std::int64_t stamp_ns, bool ok) {
    mpar_msgs::msg::TrackingStatus s;
    s.header().stamp(rt::Time{stamp_ns}.to_msg());
    s.state(ok ? 0 : 2);
    s.world_camera(conv::to_pose_msg(Eigen::Isometry3d::Identity()));
    tag_->publish(s);
  }

  std::shared_ptr<const mpar_msgs::msg::TrackingStatus> last() { return statuses_.snapshot().back(); }

  rt::Executor executor_{2};
  std::shared_ptr<rt::Node> probe_, icp_;
  std::shared_ptr<rt::Publisher<tf2_msgs::msg::TFMessage>> tf_static_;
  std::shared_ptr<rt::Publisher<mpar_msgs::msg::TrackingStatus>> tag_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::PointCloud2>> clouds_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>> status_sub_;
  mpar_test::Inbox<mpar_msgs::msg::TrackingStatus> statuses_;
};

TEST_F(IcpTrackerNode, ACloudBeforeItsTagStatusWaitsAndUsesThatFramesTagPose) {
  const std::size_t before = statuses_.size();
  publish_cloud(2 * kSecond);
  // Without its frame's tag status the cloud is not answered (a tracker that took the older
  // "lost" status would answer "waiting for a tag pose" at once).
  EXPECT_FALSE(statuses_.wait_for(before + 1, 300ms)) << "answered before its tag status: " << last()->reason();
  publish_tag(2 * kSecond, true);
  ASSERT_TRUE(statuses_.wait_for(before + 1, 10s));
  const auto s = last();
  EXPECT_EQ(rt::Time::from_msg(s->header().stamp()).ns, 2 * kSecond);
  // The tag pose was used: the registration ran (and failed on these points), no waiting.
  EXPECT_EQ(s->reason().find(kWaiting), std::string::npos) << s->reason();
  EXPECT_NE(s->reason().find("initialisation"), std::string::npos) << s->reason();
}

TEST_F(IcpTrackerNode, ACloudWhoseTagStatusNeverComesIsAnsweredByTheNextCloud) {
  const std::size_t before = statuses_.size();
  publish_cloud(3 * kSecond);
  EXPECT_FALSE(statuses_.wait_for(before + 1, 300ms));
  publish_cloud(3 * kSecond + kSecond / 5);
  ASSERT_TRUE(statuses_.wait_for(before + 1, 10s));
  const auto s = last();
  EXPECT_EQ(rt::Time::from_msg(s->header().stamp()).ns, 3 * kSecond);
  EXPECT_EQ(s->state(), 2);
  EXPECT_NE(s->reason().find(kWaiting), std::string::npos) << s->reason();
  // The second cloud waits in turn; a "lost" tag status for its frame answers it.
  publish_tag(3 * kSecond + kSecond / 5, false);
  ASSERT_TRUE(statuses_.wait_for(before + 2, 10s));
  EXPECT_EQ(rt::Time::from_msg(last()->header().stamp()).ns, 3 * kSecond + kSecond / 5);
  EXPECT_NE(last()->reason().find(kWaiting), std::string::npos) << last()->reason();
}

}  // namespace
