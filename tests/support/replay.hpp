// SPDX-License-Identifier: Apache-2.0
#pragma once
// Recorded-topic test helpers: play a bag in lock-step into pipeline components composed in this
// process, collect the pipeline's poses and projector frames, and read the recorded ground truth.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <mpar_test/inbox.hpp>

#include <tf2_msgs/msg/TFMessagePubSubTypes.h>
#include <mpar/bag/reader.hpp>
#include <mpar/conversions/geometry.hpp>
#include <mpar/conversions/image.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/runtime/names.hpp>

namespace mpar_test {

using Overrides = std::vector<std::pair<std::string, std::string>>;

/// A pipeline component of the replay: plugin, node name, parameter overrides, remaps.
struct ReplayNode {
  std::string plugin;
  std::string name;
  Overrides overrides;
  std::map<std::string, std::string> remaps;
};

struct ReplaySetup {
  std::string bag;
  std::string namespace_ = "/mpar";
  std::string params_file;  ///< the pipeline's parameter file (e.g. params/sim_planar.yaml)
  std::vector<ReplayNode> pipeline;
  std::vector<std::string> topics;                 ///< played topics (the recorded inputs, not the outputs)
  std::vector<std::string> wait_for;               ///< topics whose subscribers the player waits for
  std::string trigger_topic = "camera/image_raw";  ///< lock-step: one frame of this topic...
  std::string ack_topic = "projector/image";       ///< ...then wait for this output
  std::chrono::seconds timeout{120};
};

struct ReplayRun {
  std::map<std::int64_t, Eigen::Isometry3d> poses;            ///< T_world_camera per frame stamp (state ok)
  std::map<std::int64_t, Eigen::Isometry3d> projector_poses;  ///< T_world_projector, likewise
  std::map<std::int64_t, int> states;                         ///< pose/tracking state per frame stamp
  std::map<std::int64_t, bool> lit;                           ///< projector frame has content
  std::size_t frames = 0;                                     ///< recorded trigger-topic frames
};

inline std::string yaml_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out + "]";
}

inline std::string absolute(const std::string& ns, const std::string& topic) {
  return mpar::rt::resolve_topic_name(topic, ns, "replay", {});
}

inline std::shared_ptr<mpar::rt::Node> make_node(const ReplaySetup& s, const ReplayNode& spec) {
  mpar::rt::NodeOptions o;
  o.name = spec.name;
  o.namespace_ = s.namespace_;
  o.parameter_files = {s.params_file};
  o.parameter_overrides = spec.overrides;
  for (const auto& [from, to] : spec.remaps) o.remaps.emplace(from, to);
  return mpar::rt::make_component(spec.plugin, o);
}

/// Messages recorded on `topic`, from the bag's summary statistics.
inline std::size_t recorded_count(const std::string& bag, const std::string& topic) {
  mpar::bag::McapReader reader;
  EXPECT_TRUE(reader.open(bag).ok()) << bag;
  for (const auto& [id, c] : reader.channels()) {
    if (c.topic == topic) return reader.statistics().channel_message_counts.at(id);
  }
  return 0;
}

/// T_world_<child> of the recorded tf per stamp (e.g. child "camera_optical_frame_gt": ground truth).
inline std::map<std::int64_t, Eigen::Isometry3d> recorded_transforms(const std::string& bag,
                                                                     const std::string& tf_topic,
                                                                     const std::string& child) {
  std::map<std::int64_t, Eigen::Isometry3d> out;
  mpar::bag::McapReader reader;
  EXPECT_TRUE(reader.open(bag).ok()) << bag;
  mpar::bag::ReadFilter f;
  f.topics = {tf_topic};
  tf2_msgs::msg::TFMessagePubSubType type;
  EXPECT_TRUE(reader
                  .read_messages(f,
                                 [&](const mpar::bag::MessageView& m) {
                                   eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.size));
                                   std::memcpy(payload.data, m.data, m.size);
                                   payload.length = static_cast<uint32_t>(m.size);
                                   tf2_msgs::msg::TFMessage tf;
                                   EXPECT_TRUE(type.deserialize(&payload, &tf));
                                   for (const auto& t : tf.transforms()) {
                                     if (t.child_frame_id() == child) {
                                       out[mpar::rt::Time::from_msg(t.header().stamp()).ns] =
                                           mpar::conv::from_transform_msg(t.transform());
                                     }
                                   }
                                   return true;
                                 })
                  .ok());
  return out;
}

/// Plays s.bag into s.pipeline in lock-step and waits for a projector frame per recorded frame.
inline ReplayRun replay(const ReplaySetup& s) {
  using namespace std::chrono_literals;
  namespace rt = mpar::rt;
  rt::NodeOptions o;
  o.name = "replay_probe";
  o.namespace_ = s.namespace_;
  o.parameter_overrides = {{"use_sim_time", "true"}};
  auto probe = std::make_shared<rt::Node>(o);
  ReplayRun run;
  run.frames = recorded_count(s.bag, absolute(s.namespace_, s.trigger_topic));
  std::mutex m;
  auto track_sub = probe->create_subscription<mpar_msgs::msg::TrackingStatus>(
      "pose/tracking", rt::QoS().keep_last(100), [&](const auto& t) {
        std::lock_guard<std::mutex> l(m);
        const std::int64_t stamp = rt::Time::from_msg(t->header().stamp()).ns;
        run.states[stamp] = t->state();
        if (t->state() == mpar_msgs::msg::TrackingStatus_Constants::STATE_OK) {
          run.poses[stamp] = mpar::conv::from_pose_msg(t->world_camera());
          run.projector_poses[stamp] = mpar::conv::from_pose_msg(t->world_projector());
        }
      });
  Inbox<sensor_msgs::msg::Image> projected;
  auto proj_sub =
      probe->create_subscription<sensor_msgs::msg::Image>(s.ack_topic, rt::QoS().keep_last(100), [&](const auto& p) {
        {
          std::lock_guard<std::mutex> l(m);
          run.lit[rt::Time::from_msg(p->header().stamp()).ns] = cv::countNonZero(mpar::conv::to_mono8(*p)) > 0;
        }
        projected.push(p);
      });
  std::vector<std::shared_ptr<rt::Node>> nodes{probe};
  for (const auto& spec : s.pipeline) nodes.push_back(make_node(s, spec));
  rt::Executor executor(2);
  for (auto& n : nodes) executor.add_node(n);
  executor.start();
  std::vector<std::string> played, waited;
  for (const auto& t : s.topics) played.push_back(absolute(s.namespace_, t));
  for (const auto& t : s.wait_for) waited.push_back(absolute(s.namespace_, t));
  // The player last: its thread starts playing once the pipeline's subscriptions have matched.
  auto player = make_node(s, {"mpar::bag::PlayerComponent",
                              "player",
                              {{"bag", "\"" + s.bag + "\""},
                               {"topics", yaml_list(played)},
                               {"wait_for_subscribers", yaml_list(waited)},
                               {"lockstep_trigger_topic", absolute(s.namespace_, s.trigger_topic)},
                               {"lockstep_ack_topic", absolute(s.namespace_, s.ack_topic)},
                               {"shutdown_when_done", "false"}},
                              {}});
  executor.add_node(player);
  EXPECT_TRUE(projected.wait_for(run.frames, s.timeout))
      << projected.size() << " of " << run.frames << " projector frames";
  executor.stop();
  player.reset();
  std::lock_guard<std::mutex> l(m);
  return run;
}

/// Largest position (mm) and rotation (deg) error of `poses` against `truth` at equal stamps.
struct PoseErrors {
  double worst_mm = 0, worst_deg = 0;
  std::size_t compared = 0;
};

inline PoseErrors compare_poses(const std::map<std::int64_t, Eigen::Isometry3d>& poses,
                                const std::map<std::int64_t, Eigen::Isometry3d>& truth) {
  PoseErrors e;
  for (const auto& [stamp, T] : poses) {
    auto gt = truth.find(stamp);
    if (gt == truth.end()) continue;
    ++e.compared;
    e.worst_mm = std::max(e.worst_mm, (T.translation() - gt->second.translation()).norm() * 1e3);
    e.worst_deg =
        std::max(e.worst_deg, Eigen::AngleAxisd(T.linear().transpose() * gt->second.linear()).angle() * 180.0 / M_PI);
  }
  return e;
}

/// Every pose of `second` equals `first` bit for bit.
inline void expect_identical(const ReplayRun& first, const ReplayRun& second) {
  ASSERT_EQ(second.poses.size(), first.poses.size());
  for (const auto& [stamp, T] : first.poses) {
    ASSERT_TRUE(second.poses.count(stamp)) << "rerun has no pose at " << stamp;
    EXPECT_EQ((second.poses.at(stamp).matrix() - T.matrix()).cwiseAbs().maxCoeff(), 0.0)
        << "rerun differs at " << stamp;
  }
}

}  // namespace mpar_test
