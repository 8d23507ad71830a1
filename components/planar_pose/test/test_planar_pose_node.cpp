// SPDX-License-Identifier: Apache-2.0
// The planar_pose node composed in-process, fed hand-computed tag corners (pinhole projection of
// the shipped tag map at known poses, synthetic_view.hpp) and hand-made camera_info:
// - without the camera -> projector extrinsic it publishes pose/camera and tf world -> camera at
//   once, the status marks the projector pose absent (all NaN) and a projection generator stays
//   dark; tf_static with the extrinsic adds the projector pose and the projection lights up;
// - detections that come before their camera_info are held for it; without any camera_info a
//   frame is answered "waiting for camera/camera_info" by the node's timer after
//   camera_info_wait_s; a camera_info that changes mid-stream is taken;
// - a live quality gate (min_tags_ok) changes the verdict of the next frame, the method is refused.
#include <gtest/gtest.h>

#include <stdlib.h>

#include <random>

#include <mpar_test/inbox.hpp>

#include <mpar/conversions/geometry.hpp>
#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/geometry_msgs/PoseWithCovarianceStamped.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionStatus.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/node_common/pose_outputs.hpp>
#include <mpar/planar_pose/rig_extrinsics.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

#include "synthetic_view.hpp"

using namespace mpar;
using namespace std::chrono_literals;

namespace {

// The build's share directory: params/ and the component index (to load projection_planar).
const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1) == 0; }();
constexpr double kDeg = M_PI / 180.0;
constexpr std::int64_t kFrameNs = 33333333;
constexpr std::uint8_t kStateOk = mpar_msgs::msg::TrackingStatus_Constants::STATE_OK;
constexpr std::uint8_t kStateLost = mpar_msgs::msg::TrackingStatus_Constants::STATE_LOST;

sensor_msgs::msg::CameraInfo camera_info_msg(const planar_pose::CameraInfo& c, std::int64_t stamp_ns) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(5);
  auto m =
      conv::to_camera_info(c.K, d, static_cast<std::uint32_t>(c.width_px), static_cast<std::uint32_t>(c.height_px));
  m.header().stamp(rt::Time{stamp_ns}.to_msg());
  m.header().frame_id("camera_optical_frame");
  return m;
}

class PlanarPoseNode : public ::testing::Test {
 protected:
  void start(std::vector<std::pair<std::string, std::string>> overrides, bool with_projection = false) {
    ASSERT_TRUE(kShareDirSet);
    const std::string ns = "/planar_pose_node_test_" + std::to_string(::getpid()) + "_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    rt::NodeOptions o;
    o.name = "probe";
    o.namespace_ = ns;
    probe_ = std::make_shared<rt::Node>(o);
    tf_static_ =
        probe_->create_publisher<tf2_msgs::msg::TFMessage>("tf_static", rt::QoS::transient_local().keep_last(10));
    info_ = probe_->create_publisher<sensor_msgs::msg::CameraInfo>("camera/camera_info", rt::QoS().keep_last(10));
    detections_ = probe_->create_publisher<apriltag_msgs::msg::AprilTagDetectionArray>("tags/detections",
                                                                                       rt::QoS().keep_last(10));
    status_sub_ = probe_->create_subscription<mpar_msgs::msg::TrackingStatus>(
        "pose/tracking", rt::QoS().keep_last(100), [this](const auto& m) { statuses_.push(m); });
    pose_sub_ = probe_->create_subscription<geometry_msgs::msg::PoseWithCovarianceStamped>(
        "pose/camera", rt::QoS().keep_last(100), [this](const auto& m) { poses_.push(m); });
    tf_sub_ = probe_->create_subscription<tf2_msgs::msg::TFMessage>("tf", rt::QoS().keep_last(100),
                                                                    [this](const auto& m) { tfs_.push(m); });
    projection_sub_ = probe_->create_subscription<mpar_msgs::msg::ProjectionStatus>(
        "projection/status", rt::QoS().keep_last(100), [this](const auto& m) { projections_.push(m); });

    rt::NodeOptions po;
    po.name = "planar_pose";
    po.namespace_ = ns;
    overrides.emplace_back("tag_map_file", "params/tag_map_wall.yaml");
    po.parameter_overrides = overrides;
    pose_node_ = rt::make_component("mpar::planar_pose::PlanarPoseComponent", po);
    executor_.add_node(probe_);
    executor_.add_node(pose_node_);
    if (with_projection) {
      rt::NodeOptions jo;
      jo.name = "projection_planar";
      jo.namespace_ = ns;
      jo.parameter_overrides = {{"content_file", "params/content_planar.yaml"},
                                {"projector_info_file", "params/calibration/projector.yaml"},
                                {"max_pose_age_s", "5.0"}};
      projection_ = rt::make_component("mpar::projection_planar::ProjectionPlanarComponent", jo);
      executor_.add_node(projection_);
    }
    executor_.start();
    ASSERT_TRUE(detections_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(info_->wait_for_subscriptions(1, 10s));
    ASSERT_TRUE(status_sub_->wait_for_publishers(1, 10s));
    ASSERT_TRUE(pose_sub_->wait_for_publishers(1, 10s));
    ASSERT_TRUE(tf_sub_->wait_for_publishers(1, 10s));
    if (with_projection) {
      ASSERT_TRUE(projection_sub_->wait_for_publishers(1, 10s));
    }
  }

  void TearDown() override { executor_.stop(); }

  void publish_detections(const planar_pose::CameraInfo& camera, const Eigen::Isometry3d& T_world_camera,
                          std::int64_t stamp_ns) {
    std::mt19937 rng(3);
    apriltag_msgs::msg::AprilTagDetectionArray a;
    a.header().stamp(rt::Time{stamp_ns}.to_msg());
    a.header().frame_id("camera_optical_frame");
    for (const auto& o : planar_pose::testing::observe(map_, camera, T_world_camera, 0.0, rng)) {
      apriltag_msgs::msg::AprilTagDetection d;
      d.family(o.family);
      d.id(o.id);
      for (std::size_t k = 0; k < 4; ++k) {
        d.corners()[k].x(o.corners_px[k].x());
        d.corners()[k].y(o.corners_px[k].y());
      }
      a.detections().push_back(d);
    }
    detections_->publish(a);
  }

  void publish_extrinsic() {
    tf2_msgs::msg::TFMessage m;
    geometry_msgs::msg::TransformStamped t;
    t.header().frame_id("camera_optical_frame");
    t.child_frame_id("projector_optical_frame");
    t.transform(conv::to_transform_msg(T_camera_projector_));
    m.transforms().push_back(t);
    tf_static_->publish(m);
  }

  // The status answering the frame stamped `stamp_ns` (waits for `count` statuses in all).
  std::shared_ptr<const mpar_msgs::msg::TrackingStatus> answer(std::size_t count, std::int64_t stamp_ns) {
    if (!statuses_.wait_for(count, 20s)) return nullptr;
    for (const auto& s : statuses_.snapshot()) {
      if (rt::Time::from_msg(s->header().stamp()).ns == stamp_ns) return s;
    }
    return nullptr;
  }

  static double position_error_m(const geometry_msgs::msg::Pose& p, const Eigen::Isometry3d& truth) {
    return (conv::from_pose_msg(p).translation() - truth.translation()).norm();
  }

  planar_pose::TagMap map_ = planar_pose::load_tag_map(std::string(MPAR_SOURCE_DIR) + "/params/tag_map_wall.yaml");
  planar_pose::CameraInfo camera_ = planar_pose::testing::test_camera();
  Eigen::Isometry3d T_camera_projector_ =
      planar_pose::load_rig_extrinsics(std::string(MPAR_SOURCE_DIR) +
                                       "/params/calibration/camera_projector_extrinsics.yaml")
          .T_parent_child;
  Eigen::Isometry3d truth_ = planar_pose::testing::look_at_wall(1.2, 15 * kDeg, 0.0);
  rt::Executor executor_{2};
  std::shared_ptr<rt::Node> probe_, pose_node_, projection_;
  std::shared_ptr<rt::Publisher<tf2_msgs::msg::TFMessage>> tf_static_;
  std::shared_ptr<rt::Publisher<sensor_msgs::msg::CameraInfo>> info_;
  std::shared_ptr<rt::Publisher<apriltag_msgs::msg::AprilTagDetectionArray>> detections_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::TrackingStatus>> status_sub_;
  std::shared_ptr<rt::Subscription<geometry_msgs::msg::PoseWithCovarianceStamped>> pose_sub_;
  std::shared_ptr<rt::Subscription<tf2_msgs::msg::TFMessage>> tf_sub_;
  std::shared_ptr<rt::Subscription<mpar_msgs::msg::ProjectionStatus>> projection_sub_;
  mpar_test::Inbox<mpar_msgs::msg::TrackingStatus> statuses_;
  mpar_test::Inbox<geometry_msgs::msg::PoseWithCovarianceStamped> poses_;
  mpar_test::Inbox<tf2_msgs::msg::TFMessage> tfs_;
  mpar_test::Inbox<mpar_msgs::msg::ProjectionStatus> projections_;
};

}  // namespace

TEST_F(PlanarPoseNode, CameraPoseWithoutTheExtrinsicAndTheProjectorPoseOnceTfStaticComes) {
  start({}, /*with_projection=*/true);
  const std::int64_t t0 = probe_->now().ns;  // the projection's fail-safe compares with its clock
  info_->publish(camera_info_msg(camera_, t0));
  publish_detections(camera_, truth_, t0);
  const auto s = answer(1, t0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), kStateOk) << s->reason();
  EXPECT_EQ(s->registration_rmse_m(), 0.0);  // a tag pose
  EXPECT_LT(position_error_m(s->world_camera(), truth_), 1e-6);
  EXPECT_FALSE(node_common::has_projector_pose(s->world_projector()));
  // pose/camera and tf world -> camera for that frame.
  ASSERT_TRUE(poses_.wait_for(1, 10s));
  EXPECT_EQ(rt::Time::from_msg(poses_.snapshot()[0]->header().stamp()).ns, t0);
  EXPECT_LT(position_error_m(poses_.snapshot()[0]->pose().pose(), truth_), 1e-6);
  ASSERT_TRUE(tfs_.wait_for(1, 10s));
  const auto& t = tfs_.snapshot()[0]->transforms().at(0);
  EXPECT_EQ(t.header().frame_id(), "world");
  EXPECT_EQ(t.child_frame_id(), "camera_optical_frame");
  EXPECT_LT((conv::from_transform_msg(t.transform()).translation() - truth_.translation()).norm(), 1e-6);
  // The projection generator takes "no projector pose" as no pose: dark.
  ASSERT_TRUE(projections_.wait_for(1, 10s));
  EXPECT_FALSE(projections_.snapshot()[0]->projecting()) << projections_.snapshot()[0]->reason();

  // The extrinsic arrives on tf_static: from some frame on, both poses, and the projection lights.
  publish_extrinsic();
  std::shared_ptr<const mpar_msgs::msg::TrackingStatus> both;
  std::int64_t stamp = t0;
  for (std::size_t n = 2; n < 60 && !both; ++n) {
    stamp = probe_->now().ns;
    info_->publish(camera_info_msg(camera_, stamp));
    publish_detections(camera_, truth_, stamp);
    const auto a = answer(n, stamp);
    ASSERT_TRUE(a) << "frame " << n << " not answered";
    if (node_common::has_projector_pose(a->world_projector())) both = a;
  }
  ASSERT_TRUE(both) << "tf_static never taken";
  EXPECT_EQ(both->state(), kStateOk) << both->reason();
  EXPECT_LT((conv::from_pose_msg(both->world_projector()).matrix() - (truth_ * T_camera_projector_).matrix()).norm(),
            1e-6);
  ASSERT_TRUE(projections_.wait_for(statuses_.size(), 10s));
  bool lit = false;
  for (const auto& p : projections_.snapshot())
    lit = lit || (rt::Time::from_msg(p->header().stamp()).ns == stamp && p->projecting());
  EXPECT_TRUE(lit) << "the frame with both poses was not projected";

  // Live, while running: the generator stops showing degraded poses, and the pose node degrades
  // every pose (more tags asked for than the map has): the next frame is not projected.
  ASSERT_TRUE(projection_->try_set_parameter("allow_degraded", false).successful);
  ASSERT_TRUE(pose_node_->try_set_parameter("min_tags_ok", std::int64_t{100}).successful);
  const std::size_t answered = statuses_.size();  // before publishing: the answer may come at once
  stamp = probe_->now().ns;
  info_->publish(camera_info_msg(camera_, stamp));
  publish_detections(camera_, truth_, stamp);
  const auto degraded = answer(answered + 1, stamp);
  ASSERT_TRUE(degraded);
  EXPECT_EQ(degraded->state(), mpar_msgs::msg::TrackingStatus_Constants::STATE_DEGRADED) << degraded->reason();
  std::shared_ptr<const mpar_msgs::msg::ProjectionStatus> withheld;
  // Its projection status may already be in (then the first wait returns at once).
  for (std::size_t n = projections_.size(); n < 200 && !withheld && projections_.wait_for(n, 10s); ++n) {
    for (const auto& p : projections_.snapshot()) {
      if (rt::Time::from_msg(p->header().stamp()).ns == stamp) withheld = p;
    }
  }
  ASSERT_TRUE(withheld) << "no projection status for the degraded frame";
  EXPECT_FALSE(withheld->projecting()) << withheld->reason();
}

TEST_F(PlanarPoseNode, DetectionsBeforeTheirCameraInfoAreHeldAndAChangedCameraInfoIsTaken) {
  // A generous hold: the test must not depend on how fast this machine is.
  start({{"camera_info_wait_s", "10.0"}});
  const std::int64_t t1 = 1000 * kFrameNs;
  publish_detections(camera_, truth_, t1);  // before its camera_info: the fresh-start order
  info_->publish(camera_info_msg(camera_, t1));
  auto s = answer(1, t1);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), kStateOk) << s->reason();
  EXPECT_LT(position_error_m(s->world_camera(), truth_), 1e-6);

  // Mid-stream the camera switches to a new calibration (another resolution and focal length):
  // its detections again come first and must be solved with the new camera_info, not the old.
  planar_pose::CameraInfo wide = camera_;
  wide.width_px = 1920;
  wide.height_px = 1080;
  wide.K << 1400, 0, 959.5, 0, 1400, 539.5, 0, 0, 1;
  const std::int64_t t2 = t1 + kFrameNs;
  publish_detections(wide, truth_, t2);
  info_->publish(camera_info_msg(wide, t2));
  s = answer(2, t2);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), kStateOk) << s->reason();
  EXPECT_LT(position_error_m(s->world_camera(), truth_), 1e-6) << "solved with the old calibration";
  // Solving the new corners with the old K would be far off: the check above has teeth.
  std::mt19937 rng(3);
  const auto wrong =
      planar_pose::solve_pose(map_, camera_, std::nullopt, planar_pose::testing::observe(map_, wide, truth_, 0.0, rng),
                              planar_pose::PoseMethod::refined, planar_pose::PoseSettings{});
  EXPECT_GT((wrong.T_world_camera.translation() - truth_.translation()).norm(), 0.05);
}

TEST_F(PlanarPoseNode, WithoutCameraInfoAFrameIsAnsweredAtItsDeadlineByTheTimer) {
  start({{"camera_info_wait_s", "0.3"}});
  const auto sent = std::chrono::steady_clock::now();
  publish_detections(camera_, truth_, 5 * kFrameNs);  // the last frame of a stream: nothing follows
  const auto s = answer(1, 5 * kFrameNs);
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(s) << "never answered";
  // Not calibrated: lost, nothing solved.
  EXPECT_EQ(s->state(), kStateLost) << s->reason();
  EXPECT_EQ(s->features_used(), 0u);
  // Held for its camera_info, then answered on the deadline (not by a later message).
  EXPECT_GE(waited_s, 0.3);
  EXPECT_LT(waited_s, 5.0);
  std::printf("answered %.3f s after the detections (camera_info_wait_s 0.3)\n", waited_s);
}

TEST_F(PlanarPoseNode, LiveGateChangeAppliesToTheNextFrameAndTheMethodIsRefused) {
  start({{"camera_info_wait_s", "10.0"}});
  // Ok with min_tags_ok 2; degraded once it asks for more tags than the map has (14).
  std::int64_t t = 2000 * kFrameNs;
  info_->publish(camera_info_msg(camera_, t));
  publish_detections(camera_, truth_, t);
  auto s = answer(1, t);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), kStateOk) << s->reason();

  auto r = pose_node_->try_set_parameter("min_tags_ok", std::int64_t{100});
  ASSERT_TRUE(r.successful) << r.reason;
  r = pose_node_->try_set_parameter("method", std::string("homography"));
  EXPECT_FALSE(r.successful);
  t += kFrameNs;
  info_->publish(camera_info_msg(camera_, t));
  publish_detections(camera_, truth_, t);
  s = answer(2, t);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), mpar_msgs::msg::TrackingStatus_Constants::STATE_DEGRADED) << s->reason();
  EXPECT_EQ(s->method(), "refined");

  ASSERT_TRUE(pose_node_->try_set_parameter("min_tags_ok", std::int64_t{2}).successful);
  t += kFrameNs;
  info_->publish(camera_info_msg(camera_, t));
  publish_detections(camera_, truth_, t);
  s = answer(3, t);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state(), kStateOk) << s->reason();
}
