// SPDX-License-Identifier: Apache-2.0
// QoS::accept_best_effort: a reliable (or transient-local) subscription also takes best-effort
// writers through its companion reader, each sample exactly once, and writers count the pair as
// one subscription. The peer is a second Context: a DDS participant of its own, so every sample
// crosses DDS (shared memory / loopback), not the intra-process table.
#include <gtest/gtest.h>

#include <mpar_test/inbox.hpp>

#include <set>

#include <mpar/msgs/std_msgs/Header.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/runtime/node.hpp>

using namespace mpar::rt;
using namespace std::chrono_literals;

namespace {

using Inbox = mpar_test::Inbox<std_msgs::msg::Header>;

std::shared_ptr<Node> node_in(const std::shared_ptr<Context>& context, const std::string& name) {
  NodeOptions o;
  o.name = name;
  o.namespace_ = "/accept";
  o.context = context;
  return std::make_shared<Node>(o);
}

std::shared_ptr<const std_msgs::msg::Header> header(int i) {
  auto h = std::make_shared<std_msgs::msg::Header>();
  h->frame_id("m" + std::to_string(i));
  return h;
}

// Publishes numbered headers until `inbox` holds `n` messages (best effort may lose a sample
// written before the writer matched), then `extra` more; returns how many were published.
int publish_until(Publisher<std_msgs::msg::Header>& pub, Inbox& inbox, std::size_t n) {
  int i = 0;
  while (inbox.size() < n && i < 2000) {
    pub.publish(header(i++));
    inbox.wait_for(n, 10ms);
  }
  return i;
}

struct Peer {
  std::shared_ptr<Context> context = std::make_shared<Context>(ContextConfig::from_environment());
  std::shared_ptr<Node> node = node_in(context, "peer");
};

}  // namespace

TEST(AcceptBestEffort, BestEffortWriterReachesReliableRequest) {
  auto local = node_in(nullptr, "reliable_reader");
  Inbox inbox;
  auto sub = local->create_subscription<std_msgs::msg::Header>("be_to_reliable", QoS().keep_last(100),
                                                               [&](const auto& m) { inbox.push(m); });
  Executor executor(1);
  executor.add_node(local);
  executor.start();
  Peer peer;
  auto pub = peer.node->create_publisher<std_msgs::msg::Header>("be_to_reliable", QoS::sensor_data().keep_last(100));
  ASSERT_TRUE(pub->wait_for_subscriptions(1, 20s));
  EXPECT_EQ(pub->remote_subscription_count(), 1u) << "the companion alone is the subscription";
  ASSERT_TRUE(sub->wait_for_publishers(1, 20s));
  EXPECT_EQ(sub->publisher_count(), 1u);
  EXPECT_TRUE(sub->has_companion());
  publish_until(*pub, inbox, 5);
  executor.stop();
  EXPECT_GE(inbox.size(), 5u);
}

TEST(AcceptBestEffort, NoCompanionWhileEveryWriterSatisfiesTheRequest) {
  auto local = node_in(nullptr, "reliable_only_reader");
  Inbox inbox;
  auto sub = local->create_subscription<std_msgs::msg::Header>("reliable_only", QoS().keep_last(100),
                                                               [&](const auto& m) { inbox.push(m); });
  Executor executor(1);
  executor.add_node(local);
  executor.start();
  Peer peer;
  auto pub = peer.node->create_publisher<std_msgs::msg::Header>("reliable_only", QoS().keep_last(100));
  ASSERT_TRUE(pub->wait_for_subscriptions(1, 20s));
  ASSERT_TRUE(sub->wait_for_publishers(1, 20s));
  publish_until(*pub, inbox, 3);
  executor.stop();
  // Reliable writers cost one reader per subscription, as before the companion existed.
  EXPECT_FALSE(sub->has_companion());
  EXPECT_EQ(pub->remote_subscription_count(), 1u);
}

TEST(AcceptBestEffort, ReliableWriterIsDeliveredOnceAndInOrder) {
  auto local = node_in(nullptr, "reliable_reader2");
  Inbox inbox;
  auto sub = local->create_subscription<std_msgs::msg::Header>("reliable_once", QoS().keep_last(1000),
                                                               [&](const auto& m) { inbox.push(m); });
  Executor executor(1);
  executor.add_node(local);
  executor.start();
  Peer peer;
  // A best-effort writer on the topic makes the companion, which then also matches the
  // reliable writer: its samples must still arrive once, and the writer counts one subscription.
  auto quiet = peer.node->create_publisher<std_msgs::msg::Header>("reliable_once", QoS::sensor_data());
  auto pub = peer.node->create_publisher<std_msgs::msg::Header>("reliable_once", QoS().keep_last(1000));
  ASSERT_TRUE(sub->wait_for_publishers(2, 20s));
  ASSERT_TRUE(sub->has_companion());
  ASSERT_TRUE(pub->wait_for_subscriptions(1, 20s));
  const int first = publish_until(*pub, inbox, 1);
  constexpr int kMore = 300;
  for (int i = first; i < first + kMore; ++i) pub->publish(header(i));
  // The marker is the last sample: once it is in, every earlier reliable sample is too.
  ASSERT_TRUE(inbox.wait_for(static_cast<std::size_t>(kMore) + 1, 20s)) << inbox.size();
  EXPECT_EQ(pub->remote_subscription_count(), 1u);
  EXPECT_EQ(sub->publisher_count(), 2u);
  executor.stop();
  const auto got = inbox.snapshot();
  std::set<std::string> unique;
  int last = -1;
  for (const auto& m : got) {
    EXPECT_TRUE(unique.insert(m->frame_id()).second) << "delivered twice: " << m->frame_id();
    const int n = std::stoi(m->frame_id().substr(1));
    EXPECT_GT(n, last) << "out of order";
    last = n;
  }
  // Every sample from the first delivered one on arrived (reliable), none twice.
  EXPECT_EQ(last, first + kMore - 1);
  EXPECT_EQ(sub->dropped_count(), 0u);
}

TEST(AcceptBestEffort, TransientLocalHistoryOnceAndBestEffortLive) {
  Peer peer;
  auto latched = peer.node->create_publisher<std_msgs::msg::Header>("latched", QoS::transient_local());
  latched->publish(header(7));
  auto local = node_in(nullptr, "latched_reader");
  Inbox inbox;
  auto sub = local->create_subscription<std_msgs::msg::Header>("latched", QoS::transient_local().keep_last(10),
                                                               [&](const auto& m) { inbox.push(m); });
  Executor executor(1);
  executor.add_node(local);
  executor.start();
  ASSERT_TRUE(inbox.wait_for(1, 20s)) << "latched sample not delivered to a late subscription";
  // A best-effort volatile writer on the same topic is heard too (live samples only).
  auto live = peer.node->create_publisher<std_msgs::msg::Header>("latched", QoS::sensor_data());
  ASSERT_TRUE(live->wait_for_subscriptions(1, 20s));
  int i = 100;
  while (i < 2100) {
    live->publish(header(i++));
    bool got_live = false;
    inbox.wait_for(2, 10ms);
    for (const auto& m : inbox.snapshot()) got_live = got_live || m->frame_id() != "m7";
    if (got_live) break;
  }
  // And a second latched sample written now arrives once.
  latched->publish(header(8));
  auto has = [&](const std::string& id) {
    int n = 0;
    for (const auto& m : inbox.snapshot()) n += m->frame_id() == id;
    return n;
  };
  for (int k = 0; k < 2000 && has("m8") == 0; ++k) inbox.wait_for(inbox.size() + 1, 10ms);
  executor.stop();
  EXPECT_EQ(has("m7"), 1) << "the latched sample came twice (history through both readers)";
  EXPECT_EQ(has("m8"), 1);
  EXPECT_LT(i, 2100) << "no best-effort live sample arrived";
}

TEST(AcceptBestEffort, StrictRequestKeepsDdsMatching) {
  auto local = node_in(nullptr, "strict_reader");
  Inbox strict_inbox;
  Inbox accepting_inbox;
  auto strict = local->create_subscription<std_msgs::msg::Header>("strict", QoS().keep_last(10).strict(),
                                                                  [&](const auto& m) { strict_inbox.push(m); });
  auto accepting = local->create_subscription<std_msgs::msg::Header>("strict", QoS().keep_last(10),
                                                                     [&](const auto& m) { accepting_inbox.push(m); });
  Executor executor(1);
  executor.add_node(local);
  executor.start();
  Peer peer;
  auto pub = peer.node->create_publisher<std_msgs::msg::Header>("strict", QoS::sensor_data());
  ASSERT_TRUE(pub->wait_for_subscriptions(1, 20s));
  publish_until(*pub, accepting_inbox, 3);
  executor.stop();
  // Both readers live in one participant and see the same samples: the accepting one got
  // three, so the strict one would have too if it matched.
  EXPECT_GE(accepting_inbox.size(), 3u);
  EXPECT_EQ(strict_inbox.size(), 0u);
  EXPECT_EQ(strict->publisher_count(), 0u);
  EXPECT_EQ(pub->remote_subscription_count(), 1u);
}

TEST(AcceptBestEffort, IntraProcessFollowsTheSameRule) {
  auto node = node_in(nullptr, "intra");
  int accepted = 0;
  int strict_calls = 0;
  auto sub =
      node->create_subscription<std_msgs::msg::Header>("intra", QoS().reliable(), [&](const auto&) { ++accepted; });
  auto strict = node->create_subscription<std_msgs::msg::Header>("intra", QoS().reliable().strict(),
                                                                 [&](const auto&) { ++strict_calls; });
  auto pub = node->create_publisher<std_msgs::msg::Header>("intra", QoS::sensor_data());
  EXPECT_EQ(pub->local_subscription_count(), 1u);
  pub->publish(header(1));
  EXPECT_EQ(sub->received_count(), 1u);
  EXPECT_EQ(strict->received_count(), 0u);
}
