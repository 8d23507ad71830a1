// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>

#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/runtime/executor.hpp>

using namespace mpar::rt;
using namespace std::chrono_literals;

TEST(Executor, TimerFiresAndCallbacksThatThrowAreContained) {
  NodeOptions o;
  o.name = "exec_test";
  auto node = std::make_shared<Node>(o);
  std::mutex m;
  std::condition_variable cv;
  int ticks = 0;
  int received = 0;
  auto timer = node->create_wall_timer(5ms, [&] {
    std::lock_guard<std::mutex> l(m);
    ++ticks;
    cv.notify_all();
  });
  auto sub = node->create_subscription<std_msgs::msg::Header>("h", QoS().keep_last(10), [&](const auto& msg) {
    if (msg->frame_id() == "throw") throw std::runtime_error("bad frame");
    std::lock_guard<std::mutex> l(m);
    ++received;
    cv.notify_all();
  });
  auto pub = node->create_publisher<std_msgs::msg::Header>("h", QoS());
  Executor executor(2);
  executor.add_node(node);
  executor.start();
  std_msgs::msg::Header bad, good;
  bad.frame_id("throw");
  good.frame_id("ok");
  pub->publish(bad);
  pub->publish(good);
  {
    std::unique_lock<std::mutex> l(m);
    EXPECT_TRUE(cv.wait_for(l, 5s, [&] { return ticks >= 3 && received == 1; }));
  }
  executor.stop();
  EXPECT_EQ(sub->failed_count(), 1u);
}

TEST(Executor, SetPeriodTakesEffectWhileTheExecutorWaits) {
  NodeOptions o;
  o.name = "period_test";
  auto node = std::make_shared<Node>(o);
  std::mutex m;
  std::condition_variable cv;
  int ticks = 0;
  // An hour: without set_period no tick can come within the wait below.
  auto timer = node->create_wall_timer(3600s, [&] {
    std::lock_guard<std::mutex> l(m);
    ++ticks;
    cv.notify_all();
  });
  Executor executor(1);
  executor.add_node(node);
  executor.start();
  timer->set_period(5ms);
  EXPECT_EQ(timer->period(), 5ms);
  {
    std::unique_lock<std::mutex> l(m);
    EXPECT_TRUE(cv.wait_for(l, 10s, [&] { return ticks >= 3; })) << ticks << " ticks";
  }
  executor.stop();
  EXPECT_THROW(timer->set_period(0ns), std::invalid_argument);
}

TEST(Executor, KeepLastDropsOldestWhenTheCallbackFallsBehind) {
  NodeOptions o;
  o.name = "keep_last";
  auto node = std::make_shared<Node>(o);
  std::vector<std::string> seen;
  auto sub = node->create_subscription<std_msgs::msg::Header>(
      "k", QoS().keep_last(3), [&](const auto& msg) { seen.push_back(msg->frame_id()); });
  auto pub = node->create_publisher<std_msgs::msg::Header>("k", QoS());
  for (int i = 0; i < 10; ++i) {
    std_msgs::msg::Header h;
    h.frame_id(std::to_string(i));
    pub->publish(h);
  }
  // Nothing spins yet: the queue holds the last three.
  EXPECT_EQ(sub->dropped_count(), 7u);
  for (int i = 0; i < 3; ++i) sub->execute();
  EXPECT_EQ(seen, (std::vector<std::string>{"7", "8", "9"}));
}

#include <mpar/msgs/rosgraph_msgs/Clock.hpp>

TEST(Executor, UseSimTimeFollowsTheClockTopic) {
  NodeOptions sim;
  sim.name = "sim_clock_user";
  sim.parameter_overrides = {{"use_sim_time", "true"}};
  auto node = std::make_shared<Node>(sim);
  NodeOptions src;
  src.name = "clock_source";
  auto source = std::make_shared<Node>(src);
  auto pub = source->create_publisher<rosgraph_msgs::msg::Clock>("/clock", QoS());
  EXPECT_EQ(node->now().ns, 0);
  rosgraph_msgs::msg::Clock c;
  c.clock(Time{12'500'000'000}.to_msg());
  pub->publish(c);
  // Intra-process delivery applies /clock as it arrives, before any callback (none spins here):
  // sim time is current for every callback that runs after the clock message was published.
  EXPECT_EQ(node->now().ns, 12'500'000'000);
  EXPECT_TRUE(node->executables().empty()) << "the clock subscription queues nothing";
  EXPECT_GT(source->now().ns, 1'600'000'000'000'000'000);  // the source uses the system clock
}
