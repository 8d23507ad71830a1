// Recorded-topic test: tests/data/planar_wall.mcap (simulated rig, ground truth included) is
// played in lock-step into the planar pipeline (detector, pose, projection) composed in this
// process, with the sim's /clock as recorded. Every frame's T_world_camera is checked against the recorded
// ground truth, every frame gets a lit projector frame, and a second run gives bit-identical
// poses.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <opencv2/core.hpp>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <mpar_test/inbox.hpp>

#include <mpar/bag/reader.hpp>
#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <tf2_msgs/msg/TFMessagePubSubTypes.h>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

const std::string kBag = std::string(MPAR_TEST_DATA_DIR) + "/planar_wall.mcap";
const std::string kParams = std::string(MPAR_PARAMS_DIR);

std::shared_ptr<rt::Node> make(const std::string& plugin, const std::string& name,
                               std::vector<std::pair<std::string, std::string>> overrides = {}) {
  rt::load_component_library(plugin);
  rt::NodeOptions o;
  o.name = name;
  o.namespace_ = "/mpar";
  o.parameter_files = {kParams + "/sim_planar.yaml"};
  o.parameter_overrides = std::move(overrides);
  auto node = rt::find_component(plugin)(o);
  node->finalize_parameters();
  return node;
}

/// T_world_camera of the simulator's ground truth per stamp, read from the bag's tf.
std::map<std::int64_t, Eigen::Isometry3d> ground_truth_cameras() {
  std::map<std::int64_t, Eigen::Isometry3d> out;
  bag::McapReader reader;
  EXPECT_TRUE(reader.open(kBag).ok());
  bag::ReadFilter f;
  f.topics = {"/mpar/tf"};
  tf2_msgs::msg::TFMessagePubSubType type;
  EXPECT_TRUE(reader.read_messages(f, [&](const bag::MessageView& m) {
                      eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.size));
                      std::memcpy(payload.data, m.data, m.size);
                      payload.length = static_cast<uint32_t>(m.size);
                      tf2_msgs::msg::TFMessage tf;
                      EXPECT_TRUE(type.deserialize(&payload, &tf));
                      for (const auto& t : tf.transforms()) {
                        if (t.child_frame_id() == "camera_optical_frame_gt") {
                          out[rt::Time::from_msg(t.header().stamp()).ns] = conv::from_transform_msg(t.transform());
                        }
                      }
                      return true;
                    }).ok());
  return out;
}

struct ReplayRun {
  std::map<std::int64_t, Eigen::Isometry3d> poses;  ///< T_world_camera per frame stamp (state ok)
  std::map<std::int64_t, bool> lit;                 ///< projector frame has content
  std::size_t frames = 0;
};

ReplayRun replay() {
  rt::NodeOptions o;
  o.name = "replay_probe";
  o.namespace_ = "/mpar";
  o.parameter_overrides = {{"use_sim_time", "true"}};
  auto probe = std::make_shared<rt::Node>(o);
  ReplayRun run;
  std::mutex m;
  auto track_sub = probe->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(100), [&](const auto& t) {
        std::lock_guard<std::mutex> l(m);
        if (t->state() == 0) run.poses[rt::Time::from_msg(t->header().stamp()).ns] = conv::from_pose_msg(t->world_camera());
      });
  mpar_test::Inbox<sensor_msgs::msg::Image> projected;
  auto proj_sub = probe->create_subscription<sensor_msgs::msg::Image>("projector/image", rt::QoS().keep_last(100),
                                                                      [&](const auto& p) {
                                                                        {
                                                                          std::lock_guard<std::mutex> l(m);
                                                                          run.lit[rt::Time::from_msg(p->header().stamp()).ns] =
                                                                              cv::countNonZero(conv::to_mono8(*p)) > 0;
                                                                        }
                                                                        projected.push(p);
                                                                      });
  std::vector<std::shared_ptr<rt::Node>> nodes{probe, make("mpar::apriltag::AprilTagDetectorComponent", "apriltag_detector"),
                                               // 0.2 s between frames of the sweep: steps up to 0.32 m.
                                               make("mpar::planar_pose::PlanarPoseComponent", "planar_pose",
                                                    {{"max_jump_m", "0.5"}, {"max_jump_rad", "0.5"}}),
                                               // The bag has a frame every 0.2 s of sim time (as params/record_sim_bag.yaml).
                                               make("mpar::projection_planar::ProjectionPlanarComponent", "projection_planar",
                                                    {{"max_pose_age_s", "0.3"}})};
  rt::Executor executor(2);
  for (auto& n : nodes) executor.add_node(n);
  executor.start();
  // The player last: its thread starts playing once the pipeline's subscriptions have matched.
  auto player = make("mpar::bag::PlayerComponent", "player",
                     {{"bag", "\"" + kBag + "\""},
                      {"topics", "[/mpar/camera/image_raw, /mpar/camera/camera_info, /mpar/projector/camera_info, /mpar/tf_static, /clock]"},
                      {"wait_for_subscribers", "[/mpar/camera/image_raw, /mpar/camera/camera_info, /mpar/tf_static]"},
                      {"lockstep_trigger_topic", "/mpar/camera/image_raw"},
                      {"lockstep_ack_topic", "/mpar/projector/image"},
                      {"shutdown_when_done", "false"}});
  executor.add_node(player);
  bag::McapReader reader;
  EXPECT_TRUE(reader.open(kBag).ok());
  for (const auto& [id, c] : reader.channels()) {
    if (c.topic == "/mpar/camera/image_raw") run.frames = reader.statistics().channel_message_counts.at(id);
  }
  EXPECT_TRUE(projected.wait_for(run.frames, 120s)) << projected.size() << " of " << run.frames << " projector frames";
  executor.stop();
  player.reset();
  std::lock_guard<std::mutex> l(m);
  return run;
}

}  // namespace

TEST(PlanarReplay, PosesMatchTheRecordedGroundTruthAndRerunsAreIdentical) {
  setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1);
  const auto truth = ground_truth_cameras();
  const ReplayRun first = replay();
  ASSERT_GE(first.frames, 8U);
  ASSERT_EQ(first.poses.size(), first.frames) << "every recorded frame is tracked";
  double worst_mm = 0, worst_deg = 0;
  std::size_t compared = 0;
  for (const auto& [stamp, T] : first.poses) {
    EXPECT_TRUE(first.lit.count(stamp) && first.lit.at(stamp)) << "frame " << stamp << " was not projected";
    auto gt = truth.find(stamp);
    // The recorder closes the bag at its last camera frame; that frame's tf may come after.
    if (gt == truth.end()) continue;
    ++compared;
    const double mm = (T.translation() - gt->second.translation()).norm() * 1e3;
    const double deg = Eigen::AngleAxisd(T.linear().transpose() * gt->second.linear()).angle() * 180.0 / M_PI;
    worst_mm = std::max(worst_mm, mm);
    worst_deg = std::max(worst_deg, deg);
  }
  EXPECT_GE(compared, first.frames - 1);
  std::printf("replayed %zu frames: camera position error max %.2f mm, rotation max %.3f deg\n", first.frames, worst_mm,
              worst_deg);
  // The refined tag pose at 0.9-1.4 m with camera noise on measured 0.57 mm / 0.035 deg at worst.
  EXPECT_LT(worst_mm, 2.0);
  EXPECT_LT(worst_deg, 0.1);

  const ReplayRun second = replay();
  ASSERT_EQ(second.poses.size(), first.poses.size());
  for (const auto& [stamp, T] : first.poses) {
    ASSERT_TRUE(second.poses.count(stamp));
    EXPECT_EQ((second.poses.at(stamp).matrix() - T.matrix()).cwiseAbs().maxCoeff(), 0.0) << "rerun differs at " << stamp;
  }
}
