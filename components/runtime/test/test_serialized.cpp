// SPDX-License-Identifier: Apache-2.0
// Serialized (type-erased) endpoints: the bytes a recorder gets are the CDR of the typed message,
// a typed subscription in the same process gets a player's bytes as a message (once), and
// discovery reports the topics and types on the domain.
#include <gtest/gtest.h>

#include <mpar_test/inbox.hpp>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <sensor_msgs/msg/ImagePubSubTypes.h>
#include <mpar/msgs/sensor_msgs/CameraInfo.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/runtime/context.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/runtime/node.hpp>
#include <mpar/runtime/serialized.hpp>

using namespace mpar::rt;
using namespace std::chrono_literals;

namespace {

NodeOptions named(const std::string& name) {
  NodeOptions o;
  o.name = name;
  o.namespace_ = "/ser";
  return o;
}

sensor_msgs::msg::Image make_image(int seq) {
  sensor_msgs::msg::Image img;
  img.header().frame_id("frame" + std::to_string(seq));
  img.header().stamp().sec(seq);
  img.height(48);
  img.width(64);
  img.encoding("bgr8");
  img.step(64 * 3);
  img.data().assign(64 * 48 * 3, static_cast<std::uint8_t>(seq));
  return img;
}

SerializedMessage serialize(sensor_msgs::msg::Image img) {
  sensor_msgs::msg::ImagePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&img)());
  EXPECT_TRUE(type.serialize(&img, &payload));
  SerializedMessage out;
  out.data.assign(payload.data, payload.data + payload.length);
  return out;
}

}  // namespace

TEST(SerializedNames, RosAndDdsTypeNamesMapBothWays) {
  EXPECT_EQ(dds_type_name("sensor_msgs/msg/Image"), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(ros_type_name("sensor_msgs::msg::dds_::Image_").value_or(""), "sensor_msgs/msg/Image");
  EXPECT_EQ(ros_type_name("mpar_msgs::msg::dds_::TrackingStatus_").value_or(""), "mpar_msgs/msg/TrackingStatus");
  EXPECT_FALSE(ros_type_name("DDS::ParticipantBuiltinTopicData").has_value());
  EXPECT_FALSE(ros_type_name("sensor_msgs::msg::Image").has_value());
  for (const char* bad : {"Image", "sensor_msgs/Image", "/msg/Image", "sensor_msgs/msg/", "sensor_msgs/srv/Image"}) {
    EXPECT_THROW(dds_type_name(bad), std::invalid_argument) << bad;
  }
}

TEST(SerializedEndpoints, RecorderGetsTheCdrOfTypedMessagesOfItsOwnProcess) {
  auto node = std::make_shared<Node>(named("rec"));
  mpar_test::Inbox<SerializedMessage> inbox;
  auto sub = node->create_serialized_subscription("camera/image_raw", "sensor_msgs/msg/Image", QoS().keep_last(10),
                                                  [&](const auto& m) { inbox.push(m); });
  auto pub = node->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", QoS().keep_last(10));
  Executor ex(1);
  ex.add_node(node);
  ex.start();
  // The serialized participant is another DDS peer: wait for the match both ways.
  ASSERT_TRUE(pub->wait_for_subscriptions(1, 10s));
  ASSERT_TRUE(sub->wait_for_publishers(1, 10s));
  for (int i = 1; i <= 3; ++i) pub->publish(make_image(i));
  ASSERT_TRUE(inbox.wait_for(3, 10s));
  const auto got = inbox.snapshot();
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(got[static_cast<std::size_t>(i - 1)]->data, serialize(make_image(i)).data) << "message " << i;
  }
  ex.stop();
  EXPECT_EQ(inbox.size(), 3U);
}

TEST(SerializedEndpoints, TypedSubscriptionGetsPlayedBytesOnceAsAMessage) {
  auto node = std::make_shared<Node>(named("play"));
  mpar_test::Inbox<sensor_msgs::msg::Image> inbox;
  auto sub = node->create_subscription<sensor_msgs::msg::Image>("camera/image_raw", QoS().keep_last(10),
                                                                [&](const auto& m) { inbox.push(m); });
  auto pub = node->create_serialized_publisher("camera/image_raw", "sensor_msgs/msg/Image", QoS().keep_last(10));
  Executor ex(1);
  ex.add_node(node);
  ex.start();
  ASSERT_TRUE(pub->wait_for_subscriptions(1, 10s));
  ASSERT_TRUE(sub->wait_for_publishers(1, 10s));
  for (int i = 1; i <= 3; ++i) pub->publish(std::make_shared<SerializedMessage>(serialize(make_image(i))));
  ASSERT_TRUE(inbox.wait_for(3, 10s));
  const auto got = inbox.snapshot();
  for (int i = 1; i <= 3; ++i) {
    const auto& m = *got[static_cast<std::size_t>(i - 1)];
    EXPECT_EQ(m.header().frame_id(), "frame" + std::to_string(i));
    EXPECT_EQ(m.width(), 64U);
    EXPECT_EQ(m.data(), make_image(i).data());
  }
  // A typed publisher of the same topic in this process still reaches the subscription once.
  auto typed = node->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", QoS().keep_last(10));
  typed->publish(make_image(9));
  ASSERT_TRUE(inbox.wait_for(4, 10s));
  ex.stop();
  EXPECT_EQ(inbox.size(), 4U);
}

// A player waits only on its own side of the match, then sends at once to a best-effort reader of
// the same process (the other participant); the reader must not drop that first sample because it
// had not matched the writer yet.
TEST(SerializedEndpoints, FirstSampleReachesABestEffortReaderOfThisProcessAfterWaitForSubscriptions) {
  auto node = std::make_shared<Node>(named("first_sample"));
  Executor ex(1);
  ex.add_node(node);
  ex.start();
  for (int round = 0; round < 20; ++round) {
    const std::string topic = "first_sample_" + std::to_string(round);
    mpar_test::Inbox<sensor_msgs::msg::Image> inbox;
    auto sub = node->create_subscription<sensor_msgs::msg::Image>(topic, QoS::sensor_data(),
                                                                  [&](const auto& m) { inbox.push(m); });
    auto pub = node->create_serialized_publisher(topic, "sensor_msgs/msg/Image", QoS().keep_last(10));
    ASSERT_TRUE(pub->wait_for_subscriptions(1, 10s));
    pub->publish(std::make_shared<SerializedMessage>(serialize(make_image(round))));
    EXPECT_TRUE(inbox.wait_for(1, 5s)) << "round " << round << ": the first sample was dropped";
  }
  ex.stop();
}

// The bookkeeping behind the two-sided waits: an endpoint of this process (either participant)
// counts as matched to a peer only after its listener reported that match; endpoints of other
// processes are not known here and never hold a wait up.
TEST(MatchBook, AnEndpointOfThisProcessHasMatchedOnlyWhatItReported) {
  const auto ctx = Context::default_context();
  eprosima::fastrtps::rtps::GUID_t typed_reader, serialized_writer, peer, foreign;
  typed_reader.guidPrefix = ctx->guid_prefix(Endpoints::kTyped);
  typed_reader.entityId = eprosima::fastrtps::rtps::EntityId_t(0x00ab0c07);
  serialized_writer.guidPrefix = ctx->guid_prefix(Endpoints::kSerialized);
  serialized_writer.entityId = eprosima::fastrtps::rtps::EntityId_t(0x00ab0d03);
  peer.guidPrefix = ctx->guid_prefix(Endpoints::kSerialized);
  peer.entityId = eprosima::fastrtps::rtps::EntityId_t(0x00ab0e03);
  foreign = typed_reader;
  foreign.guidPrefix.value[0] ^= 0xff;

  EXPECT_TRUE(ctx->endpoint_has_matched(foreign, peer)) << "another process's endpoint is not waited for";
  EXPECT_FALSE(ctx->endpoint_has_matched(typed_reader, peer));
  EXPECT_FALSE(ctx->endpoint_has_matched(serialized_writer, typed_reader));
  ctx->note_match(typed_reader, peer, true);
  EXPECT_TRUE(ctx->endpoint_has_matched(typed_reader, peer));
  EXPECT_FALSE(ctx->endpoint_has_matched(typed_reader, serialized_writer)) << "a match is per peer";
  ctx->note_match(serialized_writer, typed_reader, true);
  EXPECT_TRUE(ctx->endpoint_has_matched(serialized_writer, typed_reader));
  ctx->note_match(typed_reader, peer, false);
  EXPECT_FALSE(ctx->endpoint_has_matched(typed_reader, peer)) << "an unmatched peer no longer counts";
  ctx->forget_endpoint(serialized_writer);
  EXPECT_FALSE(ctx->endpoint_has_matched(serialized_writer, typed_reader)) << "a deleted endpoint matches nothing";
}

TEST(SerializedEndpoints, DiscoveryListsTopicsTypesAndOfferedQos) {
  auto node = std::make_shared<Node>(named("disc"));
  auto image_pub = node->create_publisher<sensor_msgs::msg::Image>("camera/image_raw", QoS::sensor_data());
  auto latched_pub =
      node->create_publisher<sensor_msgs::msg::CameraInfo>("projector/camera_info", QoS::transient_local());
  auto context = Context::default_context();
  std::vector<DiscoveredTopic> topics;
  auto find = [&](const std::string& name) -> const DiscoveredTopic* {
    for (const auto& t : topics) {
      if (t.topic == name) return &t;
    }
    return nullptr;
  };
  EXPECT_TRUE(context->wait_for_discovery(
      [&](const std::vector<DiscoveredTopic>& now) {
        topics = now;
        return find("/ser/camera/image_raw") && find("/ser/projector/camera_info");
      },
      10s));
  const auto* image = find("/ser/camera/image_raw");
  const auto* latched = find("/ser/projector/camera_info");
  ASSERT_NE(image, nullptr);
  ASSERT_NE(latched, nullptr);
  EXPECT_EQ(image->ros_type, "sensor_msgs/msg/Image");
  EXPECT_EQ(image->offered.reliability, QoS::Reliability::kBestEffort);
  EXPECT_EQ(latched->ros_type, "sensor_msgs/msg/CameraInfo");
  EXPECT_EQ(latched->offered.durability, QoS::Durability::kTransientLocal);
  EXPECT_EQ(latched->offered.reliability, QoS::Reliability::kReliable);
}

TEST(SerializedEndpoints, LateTransientLocalSubscriptionGetsTheLatchedMessage) {
  auto node = std::make_shared<Node>(named("late"));
  auto pub = node->create_publisher<sensor_msgs::msg::CameraInfo>("late/camera_info", QoS::transient_local());
  sensor_msgs::msg::CameraInfo info;
  info.width(1920);
  info.header().frame_id("projector_optical_frame");
  pub->publish(info);
  mpar_test::Inbox<SerializedMessage> inbox;
  QoS qos = QoS::transient_local();
  qos.keep_last(100);
  auto sub = node->create_serialized_subscription("late/camera_info", "sensor_msgs/msg/CameraInfo", qos,
                                                  [&](const auto& m) { inbox.push(m); });
  Executor ex(1);
  ex.add_node(node);
  ex.start();
  EXPECT_TRUE(inbox.wait_for(1, 10s));
  ex.stop();
}
