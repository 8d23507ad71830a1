// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared helpers for the bag tests: temp dirs, file bytes, a seeded multi-channel bag.

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "mpar/bag/reader.hpp"
#include "mpar/bag/writer.hpp"

namespace mpar::bag::testing {

class TempDir {
 public:
  TempDir() {
    std::string t = "/tmp/mpar_bag_test_XXXXXX";
    path_ = mkdtemp(t.data());
  }
  ~TempDir() {
    std::string cmd = "rm -rf '" + path_ + "'";
    if (std::system(cmd.c_str()) != 0) ADD_FAILURE() << "cannot remove " << path_;
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

inline std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

inline void write_bytes(const std::string& path, const std::vector<uint8_t>& b) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

struct Msg {
  std::string topic;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  std::vector<uint8_t> data;
  bool operator==(const Msg& o) const {
    return topic == o.topic && sequence == o.sequence && log_time == o.log_time && publish_time == o.publish_time &&
           data == o.data;
  }
};

inline const std::vector<std::string>& bag_topics() {
  static const std::vector<std::string> t = {"/camera/image_raw", "/tf", "/camera/depth/points", "/clock"};
  return t;
}

/// Writes `n` messages round-robin over 4 channels (2 schemas shared), unique log times written
/// slightly out of order, payload sizes 0..3000 from a fixed seed. Returns them in log-time order.
inline std::vector<Msg> write_test_bag(const std::string& path, Compression c, uint64_t chunk_size, int n,
                                       uint32_t seed = 42) {
  McapWriter w;
  WriterOptions o;
  o.compression = c;
  o.chunk_size_bytes = chunk_size;
  EXPECT_TRUE(w.open(path, o).ok());
  const auto s1 = w.add_schema("sensor_msgs/msg/Image", "ros2msg", "uint8[] data\n");
  const auto s2 = w.add_schema("tf2_msgs/msg/TFMessage", "ros2msg", "float64 x\n");
  std::vector<uint16_t> ch;
  for (size_t i = 0; i < bag_topics().size(); ++i) {
    ch.push_back(w.add_channel(bag_topics()[i], i % 2 == 0 ? s1.value : s2.value, "cdr",
                               {{"offered_qos_profiles", "- history: 1"}})
                     .value);
  }
  std::mt19937 rng(seed);
  std::vector<Msg> msgs;
  for (int i = 0; i < n; ++i) {
    Msg m;
    const size_t k = static_cast<size_t>(i) % ch.size();
    m.topic = bag_topics()[k];
    m.sequence = static_cast<uint32_t>(i);
    // Unique times: base grid of 10 us, swapped pairwise now and then (out-of-order writes).
    int slot = i;
    if (i % 7 == 3) slot = i + 1;
    if (i % 7 == 4) slot = i - 1;
    if (slot >= n) slot = i;
    m.log_time = 1000000000ull + static_cast<uint64_t>(slot) * 10000ull;
    m.publish_time = m.log_time - 500;
    m.data.resize(rng() % 3000);
    for (auto& b : m.data) b = static_cast<uint8_t>(rng() % 7);  // compressible
    EXPECT_TRUE(w.write(ch[k], m.sequence, m.log_time, m.publish_time, m.data).ok());
    msgs.push_back(std::move(m));
  }
  EXPECT_TRUE(w.close().ok());
  std::stable_sort(msgs.begin(), msgs.end(), [](const Msg& a, const Msg& b) { return a.log_time < b.log_time; });
  return msgs;
}

inline Status read_all(McapReader& r, const ReadFilter& f, std::vector<Msg>& out) {
  out.clear();
  return r.read_messages(f, [&](const MessageView& v) {
    out.push_back({v.channel->topic, v.sequence, v.log_time_ns, v.publish_time_ns,
                   std::vector<uint8_t>(v.data, v.data + v.size)});
    return true;
  });
}

}  // namespace mpar::bag::testing
