// SPDX-License-Identifier: Apache-2.0
// pose_listener <topic> <count> <timeout_s>: a program of a downstream package. Subscribes to
// geometry_msgs/PoseStamped on <topic> through the installed MPAR runtime and exits 0 once it has
// received <count> poses numbered 0, 1, ... in order (frame_id "seq<i>", stamp.sec i, x = i m,
// as MPAR's rt_test_talker publishes them), 1 on a wrong pose or when <timeout_s> pass first.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <string>

#include <Eigen/Geometry>
#include <mpar/conversions/geometry.hpp>
#include <mpar/msgs/geometry_msgs/PoseStamped.hpp>
#include <mpar/runtime/executor.hpp>

namespace {

struct Progress {
  std::mutex mutex;
  std::condition_variable changed;
  int received = 0;
  std::string error;  ///< the first wrong pose, empty while all are right
};

// Checks pose number `index` against what the talker sends; empty when it matches.
std::string check_pose(const geometry_msgs::msg::PoseStamped& m, int index) {
  const std::string expected_frame = "seq" + std::to_string(index);
  if (m.header().frame_id() != expected_frame) {
    return "pose " + std::to_string(index) + ": frame_id '" + m.header().frame_id() + "', expected '" + expected_frame +
           "' (poses must arrive once each, in order)";
  }
  if (m.header().stamp().sec() != index) {
    return "pose " + std::to_string(index) + ": stamp.sec " + std::to_string(m.header().stamp().sec());
  }
  // Through mpar::conversions, to use a second exported library; the talker's x is exact.
  const Eigen::Isometry3d T = mpar::conv::from_pose_msg(m.pose());
  if (T.translation().x() != static_cast<double>(index) || !T.rotation().isIdentity(0.0)) {
    return "pose " + std::to_string(index) + ": x_m " + std::to_string(T.translation().x());
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: pose_listener <topic> <count> <timeout_s>\n");
    return 2;
  }
  try {
    const std::string topic = argv[1];
    const int count = std::stoi(argv[2]);
    const int timeout_s = std::stoi(argv[3]);
    if (count < 1 || timeout_s < 1) {
      std::fprintf(stderr, "pose_listener: count and timeout_s must be at least 1\n");
      return 2;
    }
    mpar::rt::NodeOptions options;
    options.name = "pose_listener";
    auto node = std::make_shared<mpar::rt::Node>(options);
    Progress progress;
    // Reliable and transient local like the talker's publisher: poses sent before this reader
    // matched are delivered from the writer's history.
    auto sub = node->create_subscription<geometry_msgs::msg::PoseStamped>(
        topic, mpar::rt::QoS::transient_local().keep_last(100),
        [&](const std::shared_ptr<const geometry_msgs::msg::PoseStamped>& m) {
          std::lock_guard<std::mutex> lock(progress.mutex);
          if (!progress.error.empty() || progress.received >= count) return;
          progress.error = check_pose(*m, progress.received);
          ++progress.received;
          progress.changed.notify_all();
        });
    mpar::rt::Executor executor(1);
    executor.add_node(node);
    executor.start();
    std::unique_lock<std::mutex> lock(progress.mutex);
    const bool done = progress.changed.wait_for(lock, std::chrono::seconds(timeout_s),
                                                [&] { return !progress.error.empty() || progress.received >= count; });
    const int received = progress.received;
    const std::string error = progress.error;
    lock.unlock();
    executor.stop();
    if (!done) {
      std::fprintf(stderr, "pose_listener: %d of %d poses on %s within %d s\n", received, count, topic.c_str(),
                   timeout_s);
      return 1;
    }
    if (!error.empty()) {
      std::fprintf(stderr, "pose_listener: %s\n", error.c_str());
      return 1;
    }
    std::printf("pose_listener: %d poses received in order on %s\n", received, topic.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pose_listener: %s\n", e.what());
    return 1;
  }
}
