// SPDX-License-Identifier: Apache-2.0
// Every row of docs/qos.md: the component, built from its shipped parameters, subscribes to the
// topic with that type and request, and a best-effort and a reliable publisher in another DDS
// participant both reach it. A component subscription missing from the table fails too.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <mpar/msgs/apriltag_msgs/AprilTagDetectionArray.hpp>
#include <mpar/msgs/mpar_msgs/ProjectionStatus.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorFrameTiming.hpp>
#include <mpar/msgs/mpar_msgs/ProjectorShown.hpp>
#include <mpar/msgs/mpar_msgs/TrackingStatus.hpp>
#include <mpar/msgs/nav_msgs/Odometry.hpp>
#include <mpar/msgs/rosgraph_msgs/Clock.hpp>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/sensor_msgs/Imu.hpp>
#include <mpar/msgs/sensor_msgs/PointCloud2.hpp>
#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/runtime/component.hpp>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

const std::string kNamespace = "/qos_test";

struct Row {
  std::string component;  // class, or "every node with `use_sim_time: true`"
  std::string topic;
  std::string type;
  std::string requests;
};

std::string strip(std::string s) {
  const auto b = s.find_first_not_of(" `");
  const auto e = s.find_last_not_of(" `");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// The rows of the "## Subscriptions" table.
std::vector<Row> read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<Row> rows;
  std::string line;
  bool in_section = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Subscriptions";
    if (!in_section || line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream s(line.substr(1));
    std::string cell;
    while (std::getline(s, cell, '|')) cells.push_back(strip(cell));
    if (cells.size() < 4 || cells[0] == "component" || cells[0].rfind("---", 0) == 0) continue;
    rows.push_back({cells[0], cells[1], cells[2], cells[3]});
  }
  return rows;
}

// Where each component's shipped parameters are.
struct Shipped {
  std::string file;
  std::string node;
};
const std::map<std::string, Shipped> kShipped{
    {"mpar::apriltag::AprilTagDetectorComponent", {"sim_planar.yaml", "apriltag_detector"}},
    {"mpar::planar_pose::PlanarPoseComponent", {"sim_planar.yaml", "planar_pose"}},
    {"mpar::projection_planar::ProjectionPlanarComponent", {"sim_motion.yaml", "projection_planar"}},
    {"mpar::projector_output::ProjectorOutputComponent", {"sim_planar.yaml", "projector_output"}},
    {"mpar::sim_rig::SimRigComponent", {"sim_planar.yaml", "sim_rig"}},
    {"mpar::projection_evaluator::ProjectionEvaluatorComponent", {"sim_planar.yaml", "projection_evaluator"}},
    {"mpar::icp::IcpTrackerComponent", {"sim_corner.yaml", "icp_tracker"}},
    {"mpar::projection_render::ProjectionRenderComponent", {"sim_corner.yaml", "projection_render"}},
    {"mpar::projection_check::ProjectionCheckComponent", {"experiment3.yaml", "projection_check"}},
};

std::shared_ptr<rt::Node> build(const std::string& component) {
  const auto& shipped = kShipped.at(component);
  rt::NodeOptions o;
  o.name = shipped.node;
  o.namespace_ = kNamespace;
  o.parameter_files = {std::string(MPAR_PARAMS_DIR) + "/" + shipped.file};
  o.parameter_overrides = {{"use_sim_time", "false"}};
  return rt::make_component(component, o);
}

std::map<std::string, std::shared_ptr<rt::SubscriptionBase>> subscriptions_of(const rt::Node& node) {
  std::map<std::string, std::shared_ptr<rt::SubscriptionBase>> out;
  for (const auto& e : node.executables()) {
    if (auto s = std::dynamic_pointer_cast<rt::SubscriptionBase>(e)) out[s->topic()] = s;
  }
  if (auto clock = node.clock_subscription()) out[clock->topic()] = clock;
  return out;
}

std::string resolved(const std::string& topic) { return topic[0] == '/' ? topic : kNamespace + "/" + topic; }

// Publishes default messages of `type` on `topic` with `qos` from `node`, one per call.
std::function<void()> publisher_for(rt::Node& node, const std::string& type, const std::string& topic,
                                    const rt::QoS& qos) {
  auto make = [&](auto tag) -> std::function<void()> {
    using T = decltype(tag);
    auto pub = node.create_publisher<T>(topic, qos);
    return [pub] { pub->publish(std::make_shared<const T>()); };
  };
  if (type == "sensor_msgs/msg/Image") return make(sensor_msgs::msg::Image{});
  if (type == "sensor_msgs/msg/CameraInfo") return make(sensor_msgs::msg::CameraInfo{});
  if (type == "sensor_msgs/msg/PointCloud2") return make(sensor_msgs::msg::PointCloud2{});
  if (type == "nav_msgs/msg/Odometry") return make(nav_msgs::msg::Odometry{});
  if (type == "sensor_msgs/msg/Imu") return make(sensor_msgs::msg::Imu{});
  if (type == "mpar_msgs/msg/ProjectorShown") return make(mpar_msgs::msg::ProjectorShown{});
  if (type == "mpar_msgs/msg/ProjectorFrameTiming") return make(mpar_msgs::msg::ProjectorFrameTiming{});
  if (type == "tf2_msgs/msg/TFMessage") return make(tf2_msgs::msg::TFMessage{});
  if (type == "apriltag_msgs/msg/AprilTagDetectionArray") return make(apriltag_msgs::msg::AprilTagDetectionArray{});
  if (type == "mpar_msgs/msg/TrackingStatus") return make(mpar_msgs::msg::TrackingStatus{});
  if (type == "mpar_msgs/msg/ProjectionStatus") return make(mpar_msgs::msg::ProjectionStatus{});
  if (type == "rosgraph_msgs/msg/Clock") return make(rosgraph_msgs::msg::Clock{});
  if (type == "std_msgs/msg/Header") return make(std_msgs::msg::Header{});
  throw std::runtime_error("the test has no publisher for " + type + ": add it");
}

// A publisher in a DDS participant of its own reaches `sub`: one message arrives in its queue.
// Best effort may drop a sample written before the writer has matched, so it publishes again
// until one arrives (bounded).
::testing::AssertionResult reaches(const std::shared_ptr<rt::Context>& peer, const Row& row, rt::SubscriptionBase& sub,
                                   const rt::QoS& offered, rt::Notifier& delivered) {
  rt::NodeOptions o;
  o.name = "qos_peer";
  o.namespace_ = kNamespace;
  o.context = peer;
  rt::Node node(o);
  auto publish = publisher_for(node, row.type, resolved(row.topic), offered);
  if (!sub.wait_for_publishers(1, 20s)) {
    return ::testing::AssertionFailure() << "the subscription never matched a writer offering " << offered.to_string();
  }
  const std::uint64_t before = sub.received_count();
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline) {
    // Every delivery to a subscription of the node's context bumps its notifier.
    const auto retry = std::chrono::steady_clock::now() + 100ms;
    std::uint64_t seen = delivered.generation();
    publish();
    while (sub.received_count() == before && std::chrono::steady_clock::now() < retry) {
      delivered.wait(seen, retry);
      seen = delivered.generation();
    }
    if (sub.received_count() > before) return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "nothing published with " << offered.to_string() << " arrived in 20 s";
}

class SubscriptionQos : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1);
    rows_ = read_table(std::string(MPAR_SOURCE_DIR) + "/docs/qos.md");
  }
  static std::vector<Row> rows_;
};
std::vector<Row> SubscriptionQos::rows_;

}  // namespace

TEST_F(SubscriptionQos, EveryRowIsReachedByBestEffortAndReliablePublishers) {
  ASSERT_GE(rows_.size(), 20u) << "docs/qos.md has lost rows";
  auto peer = std::make_shared<rt::Context>(rt::ContextConfig::from_environment());
  std::map<std::string, std::vector<Row>> by_component;
  for (const auto& r : rows_) by_component[r.component].push_back(r);

  for (const auto& [component, rows] : by_component) {
    SCOPED_TRACE(component);
    std::shared_ptr<rt::Node> node;
    if (component.rfind("mpar::", 0) == 0) {
      ASSERT_TRUE(kShipped.count(component)) << "no shipped parameters known for " << component;
      node = build(component);
    } else {
      // "every node with use_sim_time: true": the runtime's /clock subscription.
      rt::NodeOptions o;
      o.name = "sim_time_node";
      o.namespace_ = kNamespace;
      o.parameter_overrides = {{"use_sim_time", "true"}};
      node = std::make_shared<rt::Node>(o);
    }
    auto subs = subscriptions_of(*node);
    std::set<std::string> documented;
    for (const auto& row : rows) {
      SCOPED_TRACE(row.topic);
      documented.insert(resolved(row.topic));
      auto it = subs.find(resolved(row.topic));
      ASSERT_NE(it, subs.end()) << "the component does not subscribe to " << row.topic;
      EXPECT_EQ(it->second->ros_type(), row.type);
      EXPECT_EQ(it->second->qos().to_string(), row.requests);
      auto& notifier = *node->context()->notifier();
      EXPECT_TRUE(reaches(peer, row, *it->second, rt::QoS::sensor_data(), notifier)) << "best-effort publisher";
      EXPECT_TRUE(reaches(peer, row, *it->second, rt::QoS().keep_last(10), notifier)) << "reliable publisher";
    }
    for (const auto& [topic, sub] : subs) {
      EXPECT_TRUE(documented.count(topic)) << component << " subscribes to " << topic << " (" << sub->qos().to_string()
                                           << "), which docs/qos.md does not list";
    }
  }
}

// Negative control for the table's claim: without the companion (strict DDS matching) a
// best-effort writer does not reach a reliable request. Anchored on an event, not on time: the
// accepting subscription of the same process got the sample, the strict one did not.
TEST_F(SubscriptionQos, StrictRequestIsNotReachedByBestEffort) {
  rt::NodeOptions o;
  o.name = "strict_probe";
  o.namespace_ = kNamespace;
  auto node = std::make_shared<rt::Node>(o);
  auto strict = node->create_subscription<sensor_msgs::msg::CameraInfo>(
      "strict/camera_info", rt::QoS().keep_last(5).strict(), [](const auto&) {});
  auto accepting = node->create_subscription<sensor_msgs::msg::CameraInfo>("strict/camera_info", rt::QoS().keep_last(5),
                                                                           [](const auto&) {});
  auto peer = std::make_shared<rt::Context>(rt::ContextConfig::from_environment());
  const Row row{"probe", "strict/camera_info", "sensor_msgs/msg/CameraInfo", ""};
  ASSERT_TRUE(reaches(peer, row, *accepting, rt::QoS::sensor_data(), *node->context()->notifier()));
  EXPECT_EQ(strict->received_count(), 0u);
  EXPECT_EQ(strict->publisher_count(), 0u);
}
