// SPDX-License-Identifier: Apache-2.0
// The planar pipeline (detector, planar pose) fed by a camera that publishes the way many ROS 2
// camera drivers do: image_raw and camera_info best effort (sensor-data QoS), from another DDS
// participant. The frames are those of tests/data/planar_wall.mcap; the robot's tf_static is
// reliable transient local, as robot_state_publisher offers it. Every frame must get a pose.
#include <gtest/gtest.h>

#include <mpar/runtime/serialized.hpp>

#include "../support/replay.hpp"

using namespace mpar;
using namespace std::chrono_literals;

namespace {

struct Recorded {
  std::string topic;
  std::string type;
  std::vector<std::uint8_t> bytes;
};

std::vector<Recorded> read_bag(const std::string& path, const std::set<std::string>& topics) {
  std::vector<Recorded> out;
  bag::McapReader reader;
  EXPECT_TRUE(reader.open(path).ok()) << path;
  bag::ReadFilter f;
  f.topics.assign(topics.begin(), topics.end());
  EXPECT_TRUE(
      reader
          .read_messages(f,
                         [&](const bag::MessageView& m) {
                           const std::string type = m.schema ? m.schema->name : "";
                           out.push_back({m.channel->topic, type, std::vector<std::uint8_t>(m.data, m.data + m.size)});
                           return true;
                         })
          .ok());
  return out;
}

}  // namespace

TEST(BestEffortCamera, EveryFrameGetsAPose) {
  setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1);
  const std::string bag_path = std::string(MPAR_TEST_DATA_DIR) + "/planar_wall.mcap";
  const std::string ns = "/mpar";
  const auto recorded = read_bag(bag_path, {ns + "/camera/image_raw", ns + "/camera/camera_info", ns + "/tf_static"});
  const auto truth = mpar_test::recorded_transforms(bag_path, ns + "/tf", "camera_optical_frame_gt");

  // The pipeline under test, composed in this process.
  mpar_test::ReplaySetup setup;
  setup.namespace_ = ns;
  setup.params_file = std::string(MPAR_PARAMS_DIR) + "/sim_planar.yaml";
  const mpar_test::ReplayNode detector{
      "mpar::apriltag::AprilTagDetectorComponent", "apriltag_detector", {{"use_sim_time", "false"}}, {}};
  // 0.2 s between the recorded frames: steps up to 0.32 m.
  const mpar_test::ReplayNode pose{"mpar::planar_pose::PlanarPoseComponent",
                                   "planar_pose",
                                   {{"use_sim_time", "false"}, {"max_jump_m", "0.5"}, {"max_jump_rad", "0.5"}},
                                   {}};
  std::vector<std::shared_ptr<rt::Node>> nodes{mpar_test::make_node(setup, detector),
                                               mpar_test::make_node(setup, pose)};

  rt::NodeOptions o;
  o.name = "be_camera_probe";
  o.namespace_ = ns;
  auto probe = std::make_shared<rt::Node>(o);
  std::mutex m;
  std::map<std::int64_t, Eigen::Isometry3d> poses;
  mpar_test::Inbox<mpar_msgs::msg::TrackingStatus> statuses;
  auto track_sub = probe->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(100), [&](const auto& t) {
        if (t->state() == mpar_msgs::msg::TrackingStatus_Constants::STATE_OK) {
          std::lock_guard<std::mutex> l(m);
          poses[rt::Time::from_msg(t->header().stamp()).ns] = conv::from_pose_msg(t->world_camera());
        }
        statuses.push(t);
      });
  rt::Executor executor(2);
  for (auto& n : nodes) executor.add_node(n);
  executor.add_node(probe);
  executor.start();

  // The "driver": serialized publishers live on a DDS participant of their own, so every sample
  // crosses DDS, with the QoS a sensor-data camera driver offers.
  auto context = rt::Context::default_context();
  auto image_pub = std::make_shared<rt::SerializedPublisher>(context, ns + "/camera/image_raw", "sensor_msgs/msg/Image",
                                                             rt::QoS::sensor_data());
  auto info_pub = std::make_shared<rt::SerializedPublisher>(context, ns + "/camera/camera_info",
                                                            "sensor_msgs/msg/CameraInfo", rt::QoS::sensor_data());
  auto static_pub = std::make_shared<rt::SerializedPublisher>(context, ns + "/tf_static", "tf2_msgs/msg/TFMessage",
                                                              rt::QoS::transient_local());
  ASSERT_TRUE(image_pub->wait_for_subscriptions(1, 20s));
  ASSERT_TRUE(info_pub->wait_for_subscriptions(1, 20s)) << "a best-effort camera_info writer matched no subscription";
  ASSERT_TRUE(static_pub->wait_for_subscriptions(1, 20s));

  std::vector<std::shared_ptr<rt::SerializedMessage>> images, infos;
  for (const auto& r : recorded) {
    auto msg = std::make_shared<rt::SerializedMessage>();
    msg->data = r.bytes;
    if (r.topic == ns + "/tf_static") static_pub->publish(msg);
    if (r.topic == ns + "/camera/camera_info") infos.push_back(msg);
    if (r.topic == ns + "/camera/image_raw") images.push_back(msg);
  }
  ASSERT_EQ(images.size(), infos.size()) << "the bag has one camera_info per image";
  std::size_t frames = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    // A driver's camera_info goes out with its image; here first, as a driver that sends them
    // from one thread does (the other order is planar_pose's own test).
    info_pub->publish(infos[i]);
    image_pub->publish(images[i]);
    ++frames;
    // One frame at a time (a best-effort reader's queue is not what is tested here).
    ASSERT_TRUE(statuses.wait_for(frames, 20s)) << "no tracking status for frame " << frames;
  }
  executor.stop();
  ASSERT_EQ(frames, 8u);
  std::lock_guard<std::mutex> l(m);
  EXPECT_EQ(poses.size(), frames) << "every best-effort frame gives a pose";
  const auto e = mpar_test::compare_poses(poses, truth);
  EXPECT_GE(e.compared, frames - 1);  // the bag's last frame may lack its tf
  // The same frames in lock-step replay measured 0.57 mm / 0.035 deg at worst.
  EXPECT_LT(e.worst_mm, 2.0);
  EXPECT_LT(e.worst_deg, 0.1);
  std::printf("best-effort camera: %zu frames, %zu poses, worst %.2f mm / %.3f deg\n", frames, poses.size(), e.worst_mm,
              e.worst_deg);
}
