// SPDX-License-Identifier: Apache-2.0
// Wire compatibility with a second DDS stack as ROS 2 uses it: a Cyclone DDS peer (C, idlc,
// ROS 2-style IDL) receives our Image and TFMessage and publishes a Header we receive.
#include <gtest/gtest.h>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <random>
#include <sstream>

#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/msgs/tf2_msgs/TFMessage.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar::rt;
using namespace std::chrono_literals;

namespace {

// Cyclone on loopback only, unicast discovery to 127.0.0.1, 4 MB socket buffers for images.
const char* kCycloneConfig =
    "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "<Internal><SocketReceiveBufferSize min=\"4MB\"/></Internal></Domain></CycloneDDS>";

std::uint32_t fnv1a(const std::vector<std::uint8_t>& d) {
  std::uint32_t h = 2166136261u;
  for (auto b : d) {
    h ^= b;
    h *= 16777619u;
  }
  return h;
}

struct Peer {
  pid_t pid = -1;
  int out = -1;
  std::string buffer;

  Peer() {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(fds[1], 1);
      close(fds[0]);
      setenv("CYCLONEDDS_URI", kCycloneConfig, 1);
      execl(MPAR_CYCLONE_PEER, MPAR_CYCLONE_PEER, "/cyclone_interop", nullptr);
      _exit(127);
    }
    close(fds[1]);
    out = fds[0];
  }
  // Reads what the peer printed within `timeout`; returns false at EOF.
  bool read_some(std::chrono::milliseconds timeout) {
    pollfd p{out, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return true;
    char buf[4096];
    const ssize_t n = read(out, buf, sizeof buf);
    if (n <= 0) return false;
    buffer.append(buf, static_cast<std::size_t>(n));
    return true;
  }
  std::string line_starting(const std::string& prefix) const {
    std::istringstream s(buffer);
    std::string line;
    while (std::getline(s, line)) {
      if (line.rfind(prefix, 0) == 0) return line;
    }
    return "";
  }
  ~Peer() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
    if (out >= 0) close(out);
  }
};

}  // namespace

TEST(CycloneInterop, ImageAndTfReachCycloneAndCycloneReachesUs) {
  Peer peer;
  ASSERT_GT(peer.pid, 0);

  NodeOptions o;
  o.name = "interop";
  o.namespace_ = "/cyclone_interop";
  auto node = std::make_shared<Node>(o);
  auto image_pub = node->create_publisher<sensor_msgs::msg::Image>("image", QoS().keep_last(5));
  auto tf_pub = node->create_publisher<tf2_msgs::msg::TFMessage>("tf", QoS().keep_last(5));
  std::mutex m;
  std::condition_variable cv;
  int from_cyclone = 0;
  auto sub = node->create_subscription<std_msgs::msg::Header>("from_cyclone", QoS().keep_last(10), [&](const auto& h) {
    std::lock_guard<std::mutex> l(m);
    if (h->frame_id() == "from_cyclone") ++from_cyclone;
    cv.notify_all();
  });
  Executor executor(1);
  executor.add_node(node);
  executor.start();

  auto image = std::make_shared<sensor_msgs::msg::Image>();
  image->header().frame_id("camera_optical_frame");
  image->width(1280);
  image->height(720);
  image->encoding("bgr8");
  image->step(1280 * 3);
  std::mt19937 rng(42);
  image->data().resize(1280 * 720 * 3);
  for (auto& b : image->data()) b = static_cast<std::uint8_t>(rng());
  const std::uint32_t checksum = fnv1a(image->data());

  tf2_msgs::msg::TFMessage tf;
  geometry_msgs::msg::TransformStamped t;
  t.header().frame_id("world");
  t.child_frame_id("camera_optical_frame");
  t.transform().translation().x(0.5);
  t.transform().translation().y(-1.25);
  t.transform().translation().z(2.0);
  t.transform().rotation().w(1.0);
  tf.transforms().push_back(t);

  ASSERT_TRUE(image_pub->wait_for_subscriptions(1, 30s)) << "Cyclone reader not discovered\n" << peer.buffer;
  ASSERT_TRUE(tf_pub->wait_for_subscriptions(1, 30s));
  // Cyclone may miss samples sent right after matching: send until it reports both.
  const auto deadline = std::chrono::steady_clock::now() + 45s;
  while (std::chrono::steady_clock::now() < deadline &&
         (peer.line_starting("image").empty() || peer.line_starting("tf").empty())) {
    image_pub->publish(std::shared_ptr<const sensor_msgs::msg::Image>(image));
    tf_pub->publish(tf);
    if (!peer.read_some(200ms)) break;
  }
  char expected_image[128];
  std::snprintf(expected_image, sizeof expected_image, "image 1280 720 bgr8 2764800 %08x camera_optical_frame",
                checksum);
  EXPECT_EQ(peer.line_starting("image"), expected_image) << peer.buffer;
  EXPECT_EQ(peer.line_starting("tf"), "tf 1 world camera_optical_frame 0.500 -1.250 2.000 1.000") << peer.buffer;

  std::unique_lock<std::mutex> l(m);
  EXPECT_TRUE(cv.wait_for(l, 30s, [&] { return from_cyclone > 0; })) << "no Header from Cyclone";
  l.unlock();
  executor.stop();
}
