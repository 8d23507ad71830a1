// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <mpar_test/inbox.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <set>

#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar::rt;
using namespace std::chrono_literals;

namespace {

template <class T>
using Inbox = mpar_test::Inbox<T>;

NodeOptions named(const std::string& name) {
  NodeOptions o;
  o.name = name;
  o.namespace_ = "/ipc";
  return o;
}

std::shared_ptr<sensor_msgs::msg::Image> make_image(int seq) {
  auto img = std::make_shared<sensor_msgs::msg::Image>();
  img->header().frame_id("frame" + std::to_string(seq));
  img->height(1080);
  img->width(1920);
  img->encoding("bgr8");
  img->step(1920 * 3);
  img->data().assign(1920 * 1080 * 3, static_cast<std::uint8_t>(seq));
  return img;
}

}  // namespace

TEST(IntraProcess, SubscriberGetsThePublishedObjectItself) {
  auto pub_node = std::make_shared<Node>(named("camera"));
  auto sub_node = std::make_shared<Node>(named("detector"));
  Inbox<sensor_msgs::msg::Image> inbox;
  auto sub = sub_node->create_subscription<sensor_msgs::msg::Image>("image", QoS().keep_last(10),
                                                                    [&](const auto& m) { inbox.push(m); });
  auto pub = pub_node->create_publisher<sensor_msgs::msg::Image>("image", QoS());
  Executor executor(2);
  executor.add_node(pub_node);
  executor.add_node(sub_node);
  executor.start();

  ASSERT_EQ(pub->local_subscription_count(), 1u);
  std::vector<const sensor_msgs::msg::Image*> sent;
  for (int i = 0; i < 5; ++i) {
    auto img = make_image(i);
    sent.push_back(img.get());
    pub->publish(std::shared_ptr<const sensor_msgs::msg::Image>(img));
  }
  ASSERT_TRUE(inbox.wait_for(5, 5s));
  executor.stop();
  ASSERT_EQ(inbox.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(inbox.got[i].get(), sent[i]) << "message " << i << " was copied";
    EXPECT_EQ(inbox.got[i]->header().frame_id(), "frame" + std::to_string(i));
  }
}

TEST(IntraProcess, BestEffortOfferDoesNotReachStrictReliableRequest) {
  auto node = std::make_shared<Node>(named("qos"));
  int calls = 0;
  auto sub = node->create_subscription<std_msgs::msg::Header>("qos_topic", QoS().reliable().strict(),
                                                              [&](const auto&) { ++calls; });
  auto pub = node->create_publisher<std_msgs::msg::Header>("qos_topic", QoS::sensor_data());
  EXPECT_EQ(pub->local_subscription_count(), 0u);
  auto sensor_sub =
      node->create_subscription<std_msgs::msg::Header>("qos_topic", QoS::sensor_data(), [&](const auto&) {});
  EXPECT_EQ(pub->local_subscription_count(), 1u);
  // Without strict(), a reliable request takes best-effort writers too (docs/qos.md).
  auto accepting = node->create_subscription<std_msgs::msg::Header>("qos_topic", QoS().reliable(), [&](const auto&) {});
  EXPECT_EQ(pub->local_subscription_count(), 2u);
}

TEST(IntraProcess, RemoteSubscriberStillReceivesAndNobodyGetsItTwice) {
  // A peer process subscribes to /ipc/image and echoes each frame id on /ipc/echo.
  const std::string peer = executable_dir() + "/rt_test_peer";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(peer.c_str(), peer.c_str(), "--ros-args", "-r", "__ns:=/ipc", nullptr);
    _exit(127);
  }
  ASSERT_GT(pid, 0);

  auto pub_node = std::make_shared<Node>(named("camera2"));
  auto sub_node = std::make_shared<Node>(named("detector2"));
  Inbox<sensor_msgs::msg::Image> local;
  Inbox<std_msgs::msg::Header> echoes;
  auto sub = sub_node->create_subscription<sensor_msgs::msg::Image>("image", QoS().keep_last(100),
                                                                    [&](const auto& m) { local.push(m); });
  auto echo_sub = sub_node->create_subscription<std_msgs::msg::Header>("echo", QoS().keep_last(100),
                                                                       [&](const auto& m) { echoes.push(m); });
  auto pub = pub_node->create_publisher<sensor_msgs::msg::Image>("image", QoS().keep_last(100));
  Executor executor(2);
  executor.add_node(pub_node);
  executor.add_node(sub_node);
  executor.start();

  ASSERT_TRUE(pub->wait_for_subscriptions(2, 20s)) << "peer's reader was not discovered";
  ASSERT_TRUE(echo_sub->wait_for_publishers(1, 20s)) << "peer's echo writer was not discovered";
  EXPECT_EQ(pub->remote_subscription_count(), 1u);
  constexpr int kCount = 20;
  std::set<const void*> sent;
  for (int i = 0; i < kCount; ++i) {
    auto img = make_image(i);
    sent.insert(img.get());
    pub->publish(std::shared_ptr<const sensor_msgs::msg::Image>(img));
  }
  EXPECT_TRUE(echoes.wait_for(kCount, 30s)) << "peer echoed " << echoes.size();
  ASSERT_TRUE(local.wait_for(kCount, 5s));
  // Wait until the local inbox could have received duplicates over DDS: the echoes prove the
  // DDS samples went out and came back, so any local duplicate would have arrived by now.
  executor.stop();
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);

  EXPECT_EQ(local.size(), static_cast<std::size_t>(kCount)) << "local subscriber got duplicates";
  EXPECT_EQ(echoes.size(), static_cast<std::size_t>(kCount)) << "remote subscriber got duplicates or lost some";
  std::set<std::string> echoed;
  for (const auto& e : echoes.got) echoed.insert(e->frame_id());
  EXPECT_EQ(echoed.size(), static_cast<std::size_t>(kCount));
  for (const auto& m : local.got) EXPECT_TRUE(sent.count(m.get())) << "local message is a copy";
  EXPECT_EQ(sub->dropped_count(), 0u);
}
