// SPDX-License-Identifier: Apache-2.0
// What the writer writes for rosbag2 (Jazzy) readers: `topic_type_hash` channel metadata and the
// `rosbag2` Metadata record (serialized_metadata YAML, version 9) with its MetadataIndex. The file
// is walked record by record here, independently of MPAR's reader.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "mpar/bag/reader.hpp"
#include "mpar/bag/recording.hpp"
#include "mpar/bag/recover.hpp"
#include "mpar/bag/rosbag2_metadata.hpp"
#include "test_util.hpp"

namespace mpar::bag {
namespace {

using StringMap = std::map<std::string, std::string>;

// RIHS01 values published by ROS 2 (sources in type_hash_test.cpp).
const char* kImageHash = "RIHS01_d31d41a9a4c4bc8eae9be757b0beed306564f7526c88ea6a4588fb9582527d47";
const char* kTfHash = "RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087";
const char* kCameraInfoHash = "RIHS01_b3dfd68ff46c9d56c80fd3bd4ed22c7a4ddce8c8348f2f59c299e73118e7e275";

struct Rec {
  uint8_t opcode = 0;
  uint64_t offset = 0;  // of the opcode byte
  std::vector<uint8_t> body;
};

// Every top-level record from after the leading magic to the Footer (chunks stay opaque).
std::vector<Rec> walk(const std::vector<uint8_t>& f) {
  std::vector<Rec> out;
  size_t p = 8;
  while (p + 9 <= f.size()) {
    Rec r;
    r.opcode = f[p];
    r.offset = p;
    uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= uint64_t{f[p + 1 + i]} << (8 * i);
    if (p + 9 + len > f.size()) break;
    r.body.assign(f.begin() + static_cast<long>(p + 9), f.begin() + static_cast<long>(p + 9 + len));
    out.push_back(r);
    p += 9 + len;
    if (r.opcode == 0x02) break;  // Footer
  }
  return out;
}

struct Body {
  const std::vector<uint8_t>& b;
  size_t at = 0;
  uint64_t u(int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= uint64_t{b.at(at++)} << (8 * i);
    return v;
  }
  std::string str() {
    const auto n = static_cast<size_t>(u(4));
    std::string s(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
    at += n;
    return s;
  }
  StringMap map() {
    const size_t end = at + 4 + static_cast<size_t>(u(4));
    StringMap m;
    while (at < end) {
      std::string k = str();
      m[k] = str();
    }
    return m;
  }
};

struct Walked {
  std::vector<Rec> records;
  std::map<std::string, StringMap> channel_metadata;  // topic -> metadata
  std::vector<std::pair<uint64_t, Rec>> metadata;     // (offset, record) of Metadata records
};

Walked walk_file(const std::string& path) {
  Walked w;
  w.records = walk(testing::read_bytes(path));
  for (const auto& r : w.records) {
    if (r.opcode == 0x04 && w.metadata.empty()) {  // data-section channels (the summary repeats them)
      Body b{r.body};
      b.u(2);
      b.u(2);
      const std::string topic = b.str();
      b.str();
      w.channel_metadata[topic] = b.map();
    }
    if (r.opcode == 0x0C) w.metadata.emplace_back(r.offset, r);
  }
  return w;
}

void write_rig_bag(Recording& rec, uint64_t t0) {
  const std::vector<uint8_t> payload = {0, 1, 0, 0, 1, 2, 3, 4};
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(
        rec.write("/camera/image_raw", t0 + i * 33000000ull, t0 + i * 33000000ull, payload.data(), payload.size())
            .ok());
  }
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(rec.write("/camera/camera_info", t0 + i * 33000000ull + 5, t0, payload.data(), payload.size()).ok());
  }
  ASSERT_TRUE(rec.write("/tf_static", t0 - 1000, t0 - 1000, payload.data(), payload.size()).ok());
}

void add_rig_topics(Recording& rec) {
  ASSERT_TRUE(rec.add_topic("/camera/image_raw", "sensor_msgs/msg/Image", {QosProfile::sensor_data()}).ok());
  ASSERT_TRUE(rec.add_topic("/camera/camera_info", "sensor_msgs/msg/CameraInfo", {QosProfile::default_profile()}).ok());
  ASSERT_TRUE(rec.add_topic("/tf_static", "tf2_msgs/msg/TFMessage", {QosProfile::latched()}).ok());
}

class Rosbag2Layout : public ::testing::TestWithParam<bool> {};

TEST_P(Rosbag2Layout, ChannelHashesMetadataRecordAndIndex) {
  testing::TempDir dir;
  const std::string path = dir.file("rig_0.mcap");
  WriterOptions o;
  o.background_thread = GetParam();
  o.chunk_size_bytes = 1024;
  Recording rec;
  ASSERT_TRUE(rec.open(path, o).ok());
  add_rig_topics(rec);
  const uint64_t t0 = 1700000000000000000ull;
  write_rig_bag(rec, t0);
  ASSERT_TRUE(rec.close().ok());

  const Walked w = walk_file(path);
  // Channel metadata: the offered QoS and the RIHS01 hash, nothing else, as rosbag2 writes it.
  ASSERT_EQ(w.channel_metadata.size(), 3u);
  const std::map<std::string, std::string> want_hash = {
      {"/camera/image_raw", kImageHash}, {"/camera/camera_info", kCameraInfoHash}, {"/tf_static", kTfHash}};
  for (const auto& [topic, md] : w.channel_metadata) {
    ASSERT_EQ(md.size(), 2u) << topic;
    EXPECT_EQ(md.at("topic_type_hash"), want_hash.at(topic)) << topic;
    EXPECT_EQ(md.at("offered_qos_profiles").rfind("- history: 1\n  depth: ", 0), 0u) << topic;
  }

  // One `rosbag2` Metadata record with one key, after the last chunk and before DataEnd.
  ASSERT_EQ(w.metadata.size(), 1u);
  const uint64_t md_offset = w.metadata[0].first;
  const Rec& md = w.metadata[0].second;
  uint64_t last_chunk = 0, data_end = 0;
  for (const auto& r : w.records) {
    if (r.opcode == 0x06) last_chunk = r.offset;
    if (r.opcode == 0x0F) data_end = r.offset;
  }
  EXPECT_GT(md_offset, last_chunk);
  EXPECT_LT(md_offset, data_end);
  Body mb{md.body};
  EXPECT_EQ(mb.str(), "rosbag2");
  const StringMap entries = mb.map();
  ASSERT_EQ(entries.size(), 1u);
  const std::string yaml = entries.at("serialized_metadata");

  // Summary: a MetadataIndex pointing at that record, its SummaryOffset group, and the count.
  int indexes = 0;
  bool group = false;
  for (const auto& r : w.records) {
    if (r.opcode == 0x0D) {
      Body b{r.body};
      EXPECT_EQ(b.u(8), md_offset);
      EXPECT_EQ(b.u(8), 9 + md.body.size());
      EXPECT_EQ(b.str(), "rosbag2");
      ++indexes;
      EXPECT_GT(r.offset, data_end);
    }
    if (r.opcode == 0x0E && r.body.at(0) == 0x0D) group = true;
    if (r.opcode == 0x0B) {
      Body b{r.body};
      b.u(8 + 2 + 4 + 4);
      EXPECT_EQ(b.u(4), 1u) << "Statistics.metadata_count";
    }
  }
  EXPECT_EQ(indexes, 1);
  EXPECT_TRUE(group) << "no SummaryOffset for the MetadataIndex group";

  // The YAML as rosbag2_storage::BagMetadata encodes it, keys in its order.
  const YAML::Node m = YAML::Load(yaml);
  std::vector<std::string> keys;
  for (const auto& kv : m) keys.push_back(kv.first.as<std::string>());
  EXPECT_EQ(keys,
            (std::vector<std::string>{"version", "storage_identifier", "duration", "starting_time", "message_count",
                                      "topics_with_message_count", "compression_format", "compression_mode",
                                      "relative_file_paths", "files", "custom_data", "ros_distro"}));
  const uint64_t start = t0 - 1000, end = t0 + 4 * 33000000ull;
  EXPECT_EQ(m["version"].as<int>(), 9);
  EXPECT_EQ(m["storage_identifier"].as<std::string>(), "mcap");
  EXPECT_EQ(m["duration"]["nanoseconds"].as<uint64_t>(), end - start);
  EXPECT_EQ(m["starting_time"]["nanoseconds_since_epoch"].as<uint64_t>(), start);
  EXPECT_EQ(m["message_count"].as<uint64_t>(), 9u);
  EXPECT_EQ(m["compression_format"].as<std::string>(), "");
  EXPECT_EQ(m["compression_mode"].as<std::string>(), "");
  ASSERT_EQ(m["relative_file_paths"].size(), 1u);
  EXPECT_EQ(m["relative_file_paths"][0].as<std::string>(), "rig_0.mcap");
  ASSERT_EQ(m["files"].size(), 1u);
  EXPECT_EQ(m["files"][0]["path"].as<std::string>(), "rig_0.mcap");
  EXPECT_EQ(m["files"][0]["starting_time"]["nanoseconds_since_epoch"].as<uint64_t>(), start);
  EXPECT_EQ(m["files"][0]["duration"]["nanoseconds"].as<uint64_t>(), end - start);
  EXPECT_EQ(m["files"][0]["message_count"].as<uint64_t>(), 9u);
  EXPECT_TRUE(m["custom_data"].IsNull());
  EXPECT_EQ(m["ros_distro"].as<std::string>(), "jazzy");
  const YAML::Node topics = m["topics_with_message_count"];
  ASSERT_EQ(topics.size(), 3u);
  const std::map<std::string, std::pair<std::string, uint64_t>> want = {
      {"/camera/image_raw", {"sensor_msgs/msg/Image", 5}},
      {"/camera/camera_info", {"sensor_msgs/msg/CameraInfo", 3}},
      {"/tf_static", {"tf2_msgs/msg/TFMessage", 1}}};
  for (const auto& t : topics) {
    const YAML::Node tm = t["topic_metadata"];
    const std::string name = tm["name"].as<std::string>();
    ASSERT_EQ(want.count(name), 1u) << name;
    EXPECT_EQ(tm["type"].as<std::string>(), want.at(name).first);
    EXPECT_EQ(t["message_count"].as<uint64_t>(), want.at(name).second) << name;
    EXPECT_EQ(tm["serialization_format"].as<std::string>(), "cdr");
    EXPECT_EQ(tm["type_description_hash"].as<std::string>(), want_hash.at(name));
    // Version 9: a sequence of maps with named policies (the channel carries the numeric form).
    const YAML::Node q = tm["offered_qos_profiles"];
    ASSERT_TRUE(q.IsSequence());
    ASSERT_EQ(q.size(), 1u);
    EXPECT_EQ(q[0]["history"].as<std::string>(), "keep_last");
    EXPECT_EQ(q[0]["reliability"].as<std::string>(), name == "/camera/image_raw" ? "best_effort" : "reliable");
    EXPECT_EQ(q[0]["durability"].as<std::string>(), name == "/tf_static" ? "transient_local" : "volatile");
    EXPECT_EQ(q[0]["depth"].as<int>(), name == "/camera/image_raw" ? 5 : name == "/tf_static" ? 1 : 10);
    EXPECT_EQ(q[0]["liveliness"].as<std::string>(), "automatic");
    EXPECT_EQ(q[0]["deadline"]["sec"].as<uint64_t>(), 9223372036u);
    EXPECT_EQ(q[0]["deadline"]["nsec"].as<uint64_t>(), 854775807u);
    EXPECT_FALSE(q[0]["avoid_ros_namespace_conventions"].as<bool>());
  }

  // MPAR's own reader still reads every message.
  McapReader reader;
  ASSERT_TRUE(reader.open(path).ok());
  uint64_t n = 0;
  ASSERT_TRUE(reader.read_messages({}, [&](const MessageView&) { return ++n, true; }).ok());
  EXPECT_EQ(n, 9u);
}

INSTANTIATE_TEST_SUITE_P(InlineAndBackground, Rosbag2Layout, ::testing::Values(false, true));

TEST(Rosbag2Metadata, EmptyBagAsRosbag2WritesIt) {
  testing::TempDir dir;
  const std::string path = dir.file("empty.mcap");
  Recording rec;
  ASSERT_TRUE(rec.open(path, WriterOptions{}).ok());
  ASSERT_TRUE(rec.add_topic("/clock", "rosgraph_msgs/msg/Clock", {QosProfile::default_profile()}).ok());
  rec.set_bag_info(Rosbag2BagInfo{"", "jazzy", {{"operator", "site 4"}}});
  ASSERT_TRUE(rec.close().ok());
  const Walked w = walk_file(path);
  ASSERT_EQ(w.metadata.size(), 1u);
  Body b{w.metadata[0].second.body};
  b.str();
  const YAML::Node m = YAML::Load(b.map().at("serialized_metadata"));
  // rosbag2 starts starting_time at nanoseconds::max() and keeps it when nothing was recorded.
  EXPECT_EQ(m["starting_time"]["nanoseconds_since_epoch"].as<int64_t>(), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(m["duration"]["nanoseconds"].as<uint64_t>(), 0u);
  EXPECT_EQ(m["message_count"].as<uint64_t>(), 0u);
  ASSERT_EQ(m["topics_with_message_count"].size(), 1u);
  EXPECT_EQ(m["topics_with_message_count"][0]["message_count"].as<uint64_t>(), 0u);
  // rosgraph_msgs/msg/Clock as published (type_hash_test.cpp, source C).
  EXPECT_EQ(m["topics_with_message_count"][0]["topic_metadata"]["type_description_hash"].as<std::string>(),
            "RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564");
  EXPECT_EQ(m["custom_data"]["operator"].as<std::string>(), "site 4");
  EXPECT_EQ(m["files"][0]["path"].as<std::string>(), "empty.mcap");
}

TEST(Rosbag2Metadata, ForeignChannelMetadataIsCarriedOver) {
  // A Jazzy-style (named) QoS text, and a channel without QoS or hash (another writer's).
  Schema s{1, "std_msgs/msg/String", "ros2msg", "string data\n"};
  const std::string jazzy_qos =
      "- history: keep_all\n  depth: 0\n  reliability: best_effort\n  durability: volatile\n  deadline:\n"
      "    sec: 1\n    nsec: 500\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: "
      "manual_by_topic\n"
      "  liveliness_lease_duration:\n    sec: 2\n    nsec: 0\n  avoid_ros_namespace_conventions: true";
  std::vector<Channel> channels = {
      {0, 1, "/chatter", "cdr", {{"offered_qos_profiles", jazzy_qos}, {"topic_type_hash", "RIHS01_x"}}},
      {1, 1, "/other", "cdr", {}}};
  Statistics st;
  st.message_count = 3;
  st.message_start_time = 10;
  st.message_end_time = 40;
  st.channel_message_counts = {{0, 2}, {1, 1}};
  const YAML::Node m =
      YAML::Load(rosbag2_serialized_metadata({s}, channels, st, Rosbag2BagInfo{"x.mcap", "jazzy", {}}));
  const YAML::Node a = m["topics_with_message_count"][0]["topic_metadata"];
  EXPECT_EQ(a["offered_qos_profiles"][0]["history"].as<std::string>(), "keep_all");
  EXPECT_EQ(a["offered_qos_profiles"][0]["liveliness"].as<std::string>(), "manual_by_topic");
  EXPECT_EQ(a["offered_qos_profiles"][0]["deadline"]["nsec"].as<uint64_t>(), 500u);
  EXPECT_EQ(a["offered_qos_profiles"][0]["liveliness_lease_duration"]["sec"].as<uint64_t>(), 2u);
  EXPECT_TRUE(a["offered_qos_profiles"][0]["avoid_ros_namespace_conventions"].as<bool>());
  EXPECT_EQ(a["type_description_hash"].as<std::string>(), "RIHS01_x");
  const YAML::Node b = m["topics_with_message_count"][1];
  EXPECT_EQ(b["topic_metadata"]["type_description_hash"].as<std::string>(), "");
  EXPECT_TRUE(b["topic_metadata"]["offered_qos_profiles"].IsSequence());
  EXPECT_EQ(b["topic_metadata"]["offered_qos_profiles"].size(), 0u);
  EXPECT_EQ(b["message_count"].as<uint64_t>(), 1u);
  EXPECT_EQ(m["duration"]["nanoseconds"].as<uint64_t>(), 30u);
}

TEST(Rosbag2Metadata, RecoverWritesTheRecordForWhatItKept) {
  testing::TempDir dir;
  const std::string path = dir.file("live.mcap");
  WriterOptions o;
  o.chunk_size_bytes = 1024;
  o.compression = Compression::kNone;
  Recording rec;
  ASSERT_TRUE(rec.open(path, o).ok());
  add_rig_topics(rec);
  const std::vector<uint8_t> payload(300, 7);
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(rec.write("/camera/image_raw", 1000 + i, 1000 + i, payload.data(), payload.size()).ok());
  }
  // What a SIGKILL would leave: the flushed chunks, no summary, no Metadata record.
  ASSERT_GE(rec.writer().completed_chunks(), 3u);
  const uint64_t on_disk = rec.writer().completed_messages();
  const std::string torn = dir.file("torn.mcap");
  testing::write_bytes(torn, testing::read_bytes(path));
  ASSERT_TRUE(rec.close().ok());

  for (const auto& [in, expect] : std::vector<std::pair<std::string, uint64_t>>{{torn, on_disk}, {path, 20}}) {
    const std::string out = in + ".recovered.mcap";
    auto r = recover(in, out, WriterOptions{});
    ASSERT_TRUE(r.ok()) << r.status.to_string();
    EXPECT_EQ(r.value.messages_kept, expect);
    const Walked w = walk_file(out);
    ASSERT_EQ(w.metadata.size(), 1u) << in << ": exactly one rosbag2 record (an old one is not copied)";
    Body b{w.metadata[0].second.body};
    EXPECT_EQ(b.str(), "rosbag2");
    const YAML::Node m = YAML::Load(b.map().at("serialized_metadata"));
    EXPECT_EQ(m["message_count"].as<uint64_t>(), expect) << in;
    EXPECT_EQ(m["relative_file_paths"][0].as<std::string>(), out.substr(out.rfind('/') + 1));
    EXPECT_EQ(w.channel_metadata.at("/camera/image_raw").at("topic_type_hash"), kImageHash);
    McapReader reader;
    ASSERT_TRUE(reader.open(out).ok()) << in;
    EXPECT_TRUE(reader.indexed());
  }
}

TEST(Rosbag2Metadata, WriteMetadataErrors) {
  McapWriter w;
  EXPECT_EQ(w.write_metadata("rosbag2", {}).code, ErrorCode::kNotOpen);
  testing::TempDir dir;
  ASSERT_TRUE(w.open(dir.file("m.mcap")).ok());
  const Status s = w.write_metadata("", {{"k", "v"}});
  EXPECT_EQ(s.code, ErrorCode::kInvalidArgument);
  EXPECT_NE(s.message.find("name must not be empty"), std::string::npos);
  EXPECT_TRUE(w.write_metadata("site", {{"k", "v"}}).ok());
  EXPECT_EQ(w.statistics().metadata_count, 1u);
  EXPECT_TRUE(w.close().ok());
}

}  // namespace
}  // namespace mpar::bag
