// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "mpar/bag/reader.hpp"
#include "mpar/bag/writer.hpp"
#include "test_util.hpp"

namespace mpar::bag {
namespace {

using testing::Msg;

std::vector<Msg> filtered(const std::vector<Msg>& all, const ReadFilter& f) {
  std::vector<Msg> out;
  for (const auto& m : all) {
    const bool topic_ok = f.topics.empty() || std::find(f.topics.begin(), f.topics.end(), m.topic) != f.topics.end();
    if (topic_ok && m.log_time >= f.start_time_ns && m.log_time < f.end_time_ns) out.push_back(m);
  }
  return out;
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, AllMessagesBackInLogTimeOrder) {
  testing::TempDir dir;
  const std::string path = dir.file("rt.mcap");
  const auto expected = testing::write_test_bag(path, GetParam(), 8192, 600);
  McapReader r;
  ASSERT_TRUE(r.open(path).ok());
  EXPECT_TRUE(r.indexed()) << r.summary_status().to_string();
  EXPECT_GT(r.chunk_indexes().size(), 20u);
  std::vector<Msg> got;
  ASSERT_TRUE(testing::read_all(r, {}, got).ok());
  ASSERT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected);

  const Statistics& st = r.statistics();
  EXPECT_EQ(st.message_count, 600u);
  EXPECT_EQ(st.schema_count, 2u);
  EXPECT_EQ(st.channel_count, 4u);
  EXPECT_EQ(st.chunk_count, r.chunk_indexes().size());
  EXPECT_EQ(st.message_start_time, expected.front().log_time);
  EXPECT_EQ(st.message_end_time, expected.back().log_time);
  for (const auto& [id, n] : st.channel_message_counts) EXPECT_EQ(n, 150u) << id;

  const BagInfo info = r.info();
  EXPECT_EQ(info.message_count, 600u);
  EXPECT_EQ(info.duration_ns, expected.back().log_time - expected.front().log_time);
  ASSERT_EQ(info.compression.size(), 1u);
  EXPECT_EQ(info.compression[0], compression_name(GetParam()));
  ASSERT_EQ(info.topics.size(), 4u);
  EXPECT_EQ(info.topics[0].topic, "/camera/image_raw");
  EXPECT_EQ(info.topics[0].type, "sensor_msgs/msg/Image");
  EXPECT_EQ(info.topics[0].serialization_format, "cdr");
  EXPECT_EQ(info.topics[0].message_count, 150u);
  const std::string text = format_info(info);
  EXPECT_NE(text.find("Messages:          600"), std::string::npos) << text;
  EXPECT_NE(text.find("Topic: /tf | Type: tf2_msgs/msg/TFMessage | Count: 150 | Serialization Format: cdr"),
            std::string::npos)
      << text;
}

TEST_P(RoundTrip, IndexedSeeksReturnExactlyTheWindow) {
  testing::TempDir dir;
  const std::string path = dir.file("seek.mcap");
  const auto all = testing::write_test_bag(path, GetParam(), 4096, 500);
  McapReader r;
  ASSERT_TRUE(r.open(path).ok());
  ASSERT_TRUE(r.indexed());
  const uint64_t t0 = all.front().log_time;
  std::vector<ReadFilter> filters = {
      {t0 + 1000000, t0 + 2000000, {}},       // a middle window, all topics
      {t0 + 1000000, t0 + 2000000, {"/tf"}},  // one topic
      {t0, t0 + 1, {}},                       // only the first message
      {t0 + 10000 * 137, t0 + 10000 * 137 + 1, {"/camera/depth/points", "/clock"}},
      {0, t0, {}},                                // before the first message
      {all.back().log_time + 1, UINT64_MAX, {}},  // after the last
      {0, UINT64_MAX, {"/no/such/topic"}},
      {t0 + 3000000, UINT64_MAX, {"/clock", "/camera/image_raw"}},
  };
  for (size_t i = 0; i < filters.size(); ++i) {
    std::vector<Msg> got;
    ASSERT_TRUE(testing::read_all(r, filters[i], got).ok()) << i;
    const auto want = filtered(all, filters[i]);
    EXPECT_EQ(got.size(), want.size()) << "filter " << i;
    EXPECT_TRUE(got == want) << "filter " << i;
  }
  // Stopping early from the callback.
  int n = 0;
  ASSERT_TRUE(r.read_messages({}, [&](const MessageView&) { return ++n < 5; }).ok());
  EXPECT_EQ(n, 5);
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4),
                         [](const auto& info) {
                           const char* n = compression_name(info.param);
                           return std::string(*n != 0 ? n : "none");
                         });

TEST(LinearFallback, SummaryCutOffStillReadsEverything) {
  testing::TempDir dir;
  const std::string path = dir.file("full.mcap");
  const auto all = testing::write_test_bag(path, Compression::kZstd, 4096, 300);
  McapReader full;
  ASSERT_TRUE(full.open(path).ok());
  auto bytes = testing::read_bytes(path);
  const auto& last = full.chunk_indexes().back();
  uint64_t pos = last.chunk_start_offset + last.chunk_length + last.message_index_length;
  ASSERT_EQ(bytes[pos], 0x0F) << "DataEnd directly after the last chunk's message indexes";
  for (uint64_t cut : {pos + 13, pos + 13 + 40, static_cast<uint64_t>(bytes.size() - 1)}) {
    const std::string cut_path = dir.file("cut_" + std::to_string(cut) + ".mcap");
    testing::write_bytes(cut_path, std::vector<uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    McapReader r;
    const Status s = r.open(cut_path);
    ASSERT_TRUE(s.ok()) << s.to_string();
    EXPECT_FALSE(r.indexed());
    EXPECT_FALSE(r.summary_status().ok());
    EXPECT_EQ(r.statistics().message_count, 300u);
    EXPECT_EQ(r.chunk_indexes().size(), full.chunk_indexes().size());
    std::vector<Msg> got;
    ASSERT_TRUE(testing::read_all(r, {}, got).ok());
    EXPECT_TRUE(got == all);
    const ReadFilter f{all[100].log_time, all[200].log_time, {"/tf"}};
    ASSERT_TRUE(testing::read_all(r, f, got).ok());
    EXPECT_EQ(got, filtered(all, f));
    EXPECT_EQ(r.info().message_count, 300u);
    EXPECT_FALSE(r.info().indexed);
  }
}

TEST(LinearFallback, CorruptSummaryCrcFallsBackWithReason) {
  testing::TempDir dir;
  const std::string path = dir.file("s.mcap");
  const auto all = testing::write_test_bag(path, Compression::kLz4, 4096, 200);
  auto bytes = testing::read_bytes(path);
  bytes[bytes.size() - 8 - 29 - 20] ^= 0x40;  // inside the SummaryOffset records
  testing::write_bytes(path, bytes);
  McapReader r;
  ASSERT_TRUE(r.open(path).ok());
  EXPECT_FALSE(r.indexed());
  EXPECT_EQ(r.summary_status().code, ErrorCode::kCrcMismatch) << r.summary_status().to_string();
  std::vector<Msg> got;
  ASSERT_TRUE(testing::read_all(r, {}, got).ok());
  EXPECT_TRUE(got == all);
}

TEST(LinearFallback, ForcedLinearEqualsIndexed) {
  testing::TempDir dir;
  const std::string path = dir.file("f.mcap");
  const auto all = testing::write_test_bag(path, Compression::kZstd, 4096, 250);
  McapReader r;
  ReaderOptions o;
  o.use_summary = false;
  ASSERT_TRUE(r.open(path, o).ok());
  EXPECT_FALSE(r.indexed());
  std::vector<Msg> got;
  ASSERT_TRUE(testing::read_all(r, {}, got).ok());
  EXPECT_TRUE(got == all);
}

TEST(Writer, BackgroundThreadWritesTheSameBytes) {
  testing::TempDir dir;
  for (Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    std::vector<std::vector<uint8_t>> files;
    for (bool background : {false, true}) {
      const std::string path = dir.file(background ? "bg.mcap" : "fg.mcap");
      McapWriter w;
      WriterOptions o;
      o.compression = c;
      o.chunk_size_bytes = 4096;
      o.background_thread = background;
      o.max_queued_chunks = 1;
      ASSERT_TRUE(w.open(path, o).ok());
      const auto s = w.add_schema("a/msg/B", "ros2msg", "uint8[] data\n");
      const auto ch = w.add_channel("/a", s.value, "cdr", {});
      for (uint32_t i = 0; i < 400; ++i) {
        if (i == 200) {
          ASSERT_TRUE(w.add_channel("/late", s.value, "cdr", {}).ok());  // while chunks are queued
        }
        std::vector<uint8_t> p(100 + i % 700, static_cast<uint8_t>(i));
        ASSERT_TRUE(w.write(i >= 200 && i % 2 == 0 ? 1 : ch.value, i, 1000 + i, 1000 + i, p).ok());
      }
      ASSERT_TRUE(w.close().ok());
      EXPECT_EQ(w.completed_messages(), 400u);
      files.push_back(testing::read_bytes(path));
    }
    EXPECT_EQ(files[0], files[1]) << compression_name(c);
  }
}

TEST(Writer, IoErrorsAreStatusesNotExceptions) {
  McapWriter w;
  const Status s = w.open("/nonexistent_dir_mpar/x.mcap");
  EXPECT_EQ(s.code, ErrorCode::kIo);
  EXPECT_NE(s.message.find("/nonexistent_dir_mpar/x.mcap"), std::string::npos) << s.message;
  EXPECT_EQ(w.write(0, 0, 0, 0, nullptr, 0).code, ErrorCode::kNotOpen);

  // /dev/full: every flush fails with ENOSPC ("disk full").
  McapWriter full;
  const Status s2 = full.open("/dev/full");
  EXPECT_EQ(s2.code, ErrorCode::kIo) << s2.to_string();
  EXPECT_NE(s2.message.find("No space"), std::string::npos) << s2.message;
  EXPECT_FALSE(full.is_open());
  EXPECT_EQ(full.add_schema("a", "b", "c").status.code, ErrorCode::kNotOpen);
}

TEST(Writer, RejectsUnknownIdsAndBadOptions) {
  testing::TempDir dir;
  McapWriter w;
  ASSERT_TRUE(w.open(dir.file("x.mcap")).ok());
  EXPECT_EQ(w.add_channel("/a", 3, "cdr", {}).status.code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(w.write(0, 0, 0, 0, nullptr, 0).code, ErrorCode::kInvalidArgument);
  EXPECT_TRUE(w.close().ok());

  WriterOptions bad;
  bad.profile = "";
  bad.chunk_size_bytes = 10;
  bad.compression_level = 40;
  McapWriter w2;
  try {
    (void)w2.open(dir.file("y.mcap"), bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("profile"), std::string::npos) << m;
    EXPECT_NE(m.find("chunk_size_bytes"), std::string::npos) << m;
    EXPECT_NE(m.find("compression_level"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace mpar::bag
