// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdio>

#include "mpar/bag/reader.hpp"
#include "mpar/bag/recording.hpp"

using namespace mpar::bag;

TEST(Recording, ChannelsCarrySchemaAndOfferedQosAndMessagesComeBack) {
  const std::string path = ::testing::TempDir() + "recording_test.mcap";
  Recording rec;
  ASSERT_TRUE(rec.open(path, WriterOptions{}).ok());
  ASSERT_TRUE(rec.add_topic("/camera/image_raw", "sensor_msgs/msg/Image", {QosProfile::sensor_data()}).ok());
  ASSERT_TRUE(rec.add_topic("/tf_static", "tf2_msgs/msg/TFMessage", {QosProfile::latched()}).ok());
  ASSERT_TRUE(rec.add_topic("/camera/image_raw", "sensor_msgs/msg/Image", {}).ok()) << "adding twice is a no-op";
  const std::vector<uint8_t> bytes = {0, 1, 0, 0, 42, 43};
  for (uint64_t i = 0; i < 5; ++i)
    ASSERT_TRUE(rec.write("/camera/image_raw", 100 + i, 100 + i, bytes.data(), bytes.size()).ok());
  ASSERT_TRUE(rec.write("/tf_static", 90, 90, bytes.data(), bytes.size()).ok());
  const Status unknown = rec.add_topic("/x", "my_msgs/msg/Unknown", {});
  EXPECT_EQ(unknown.code, ErrorCode::kInvalidArgument);
  EXPECT_NE(unknown.message.find("my_msgs/msg/Unknown"), std::string::npos);
  EXPECT_EQ(rec.write("/not_added", 1, 1, bytes.data(), bytes.size()).code, ErrorCode::kInvalidArgument);
  ASSERT_TRUE(rec.close().ok());

  McapReader reader;
  ASSERT_TRUE(reader.open(path).ok());
  ASSERT_EQ(reader.channels().size(), 2U);
  std::map<std::string, const Channel*> by_topic;
  for (const auto& [id, c] : reader.channels()) by_topic[c.topic] = &c;
  const auto& image = *by_topic.at("/camera/image_raw");
  EXPECT_EQ(image.message_encoding, "cdr");
  EXPECT_EQ(reader.schemas().at(image.schema_id).name, "sensor_msgs/msg/Image");
  EXPECT_EQ(reader.schemas().at(image.schema_id).encoding, "ros2msg");
  const auto qos = qos_profiles_from_yaml(by_topic.at("/tf_static")->metadata.at("offered_qos_profiles"));
  ASSERT_EQ(qos.size(), 1U);
  EXPECT_EQ(qos[0].durability, QosProfile::Durability::kTransientLocal);
  std::vector<uint32_t> sequences;
  ASSERT_TRUE(reader
                  .read_messages({},
                                 [&](const MessageView& m) {
                                   if (m.channel->topic == "/camera/image_raw") sequences.push_back(m.sequence);
                                   EXPECT_EQ(std::vector<uint8_t>(m.data, m.data + m.size), bytes);
                                   return true;
                                 })
                  .ok());
  EXPECT_EQ(sequences, (std::vector<uint32_t>{1, 2, 3, 4, 5}));
  std::remove(path.c_str());
}
