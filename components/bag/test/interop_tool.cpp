// SPDX-License-Identifier: Apache-2.0
// Interop helper for tests/mcap_interop:
//   mpar_bag_interop_tool write-sample <out.mcap> <none|zstd|lz4>
//   mpar_bag_interop_tool check-foreign <in.mcap> <frames>
//   mpar_bag_interop_tool write-recording <out.mcap>   (the sample through Recording: rosbag2 layout
//                                                      with topic_type_hash and the rosbag2 record)
// check-foreign reads a bag written by the reference TypeScript writer and checks every field.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <string>

#include "mpar/bag/reader.hpp"
#include "mpar/bag/recording.hpp"
#include "sample_bag.hpp"

using namespace mpar::bag;

namespace {

int write_sample(const std::string& path, const std::string& compression) {
  WriterOptions o;
  if (compression == "none") {
    o.compression = Compression::kNone;
  } else if (compression == "zstd") {
    o.compression = Compression::kZstd;
  } else if (compression == "lz4") {
    o.compression = Compression::kLz4;
  } else {
    std::fprintf(stderr, "unknown compression %s\n", compression.c_str());
    return 2;
  }
  o.chunk_size_bytes = 2048;  // several chunks even for the small sample
  const Status s = testing::write_sample_bag(path, o, testing::SampleSpec{});
  if (!s.ok()) {
    std::fprintf(stderr, "write-sample: %s\n", s.to_string().c_str());
    return 1;
  }
  std::printf("wrote %s (%s)\n", path.c_str(), compression.c_str());
  return 0;
}

int write_recording(const std::string& path) {
  const testing::SampleSpec spec;
  WriterOptions o;
  o.chunk_size_bytes = 2048;
  Recording rec;
  Status s = rec.open(path, o);
  if (s.ok()) s = rec.add_topic(testing::kImageTopic, "sensor_msgs/msg/Image", {QosProfile::sensor_data()});
  if (s.ok()) s = rec.add_topic(testing::kTfTopic, "tf2_msgs/msg/TFMessage", {QosProfile::default_profile()});
  if (s.ok()) s = rec.add_topic(testing::kCloudTopic, "sensor_msgs/msg/PointCloud2", {QosProfile::sensor_data()});
  rec.set_bag_info(Rosbag2BagInfo{"", "jazzy", {{"recorded_by", "mpar_bag_interop_tool"}}});
  for (int f = 0; s.ok() && f < spec.frames; ++f) {
    const uint64_t t = spec.t0_ns + static_cast<uint64_t>(f) * spec.period_ns;
    const auto image = testing::image_cdr(spec, f);
    const auto tf = testing::tf_cdr(spec, f);
    const auto cloud = testing::cloud_cdr(spec, f);
    s = rec.write(testing::kImageTopic, t, t, image.data(), image.size());
    if (s.ok()) s = rec.write(testing::kTfTopic, t + 1000, t + 1000, tf.data(), tf.size());
    if (s.ok()) s = rec.write(testing::kCloudTopic, t + 2000, t + 2000, cloud.data(), cloud.size());
  }
  const Status c = rec.close();
  if (s.ok()) s = c;
  if (!s.ok()) {
    std::fprintf(stderr, "write-recording: %s\n", s.to_string().c_str());
    return 1;
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

int check_foreign(const std::string& path, int frames, bool use_summary) {
  McapReader r;
  ReaderOptions ro;
  ro.use_summary = use_summary;
  Status s = r.open(path, ro);
  int failures = 0;
  auto fail = [&](const std::string& what) {
    std::fprintf(stderr, "check-foreign %s: %s\n", path.c_str(), what.c_str());
    ++failures;
  };
  if (!s.ok()) {
    fail("open: " + s.to_string());
    return 1;
  }
  if (use_summary && !r.indexed()) fail("summary not usable: " + r.summary_status().to_string());
  if (r.header().profile != "ros2") fail("profile " + r.header().profile);
  const std::map<std::string, std::string> types = {{testing::kImageTopic, "sensor_msgs/msg/Image"},
                                                    {testing::kTfTopic, "tf2_msgs/msg/TFMessage"},
                                                    {testing::kCloudTopic, "sensor_msgs/msg/PointCloud2"}};
  for (const auto& [id, ch] : r.channels()) {
    auto t = types.find(ch.topic);
    if (t == types.end()) {
      fail("unexpected topic " + ch.topic);
      continue;
    }
    const auto sc = r.schemas().find(ch.schema_id);
    if (sc == r.schemas().end() || sc->second.name != t->second || sc->second.encoding != "ros2msg") {
      fail("schema of " + ch.topic);
    }
    if (ch.message_encoding != "cdr") fail("message encoding of " + ch.topic);
    if (ch.metadata.count("offered_qos_profiles") == 0) fail("no offered_qos_profiles on " + ch.topic);
  }
  if (r.channels().size() != 3) fail("expected 3 channels");
  std::map<std::string, std::set<int>> seen;
  uint64_t count = 0;
  const testing::SampleSpec spec;
  s = r.read_messages({}, [&](const MessageView& m) {
    int frame = -1;
    const std::string e = testing::check_sample_message(spec, m.channel->topic, m.data, m.size, &frame);
    if (!e.empty()) fail(m.channel->topic + " message " + std::to_string(count) + ": " + e);
    if (!seen[m.channel->topic].insert(frame).second) fail("duplicate frame on " + m.channel->topic);
    ++count;
    return true;
  });
  if (!s.ok()) fail("read: " + s.to_string());
  for (const auto& [topic, type] : types) {
    if (seen[topic].size() != static_cast<size_t>(frames)) {
      fail(topic + ": " + std::to_string(seen[topic].size()) + " frames, expected " + std::to_string(frames));
    }
  }
  if (r.statistics().message_count != count) fail("statistics message_count differs from content");
  std::printf("check-foreign %s (%s): %llu messages, %d failures\n", path.c_str(), use_summary ? "indexed" : "linear",
              static_cast<unsigned long long>(count), failures);
  return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "write-sample") == 0) return write_sample(argv[2], argv[3]);
  if (argc == 3 && std::strcmp(argv[1], "write-recording") == 0) return write_recording(argv[2]);
  if (argc == 4 && std::strcmp(argv[1], "check-foreign") == 0) {
    const int frames = std::atoi(argv[3]);
    const int a = check_foreign(argv[2], frames, true);
    const int b = check_foreign(argv[2], frames, false);
    return a != 0 || b != 0 ? 1 : 0;
  }
  std::fprintf(stderr,
               "usage: %s write-sample <out.mcap> <none|zstd|lz4>\n"
               "       %s check-foreign <in.mcap> <frames>\n"
               "       %s write-recording <out.mcap>\n",
               argv[0], argv[0], argv[0]);
  return 2;
}
