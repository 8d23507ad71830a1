// SPDX-License-Identifier: Apache-2.0
// Layouts the MCAP specification allows but MPAR's writer never produces, written byte by byte:
// messages outside chunks in no time order, with a summary that has Statistics, Schema and
// Channel records but no chunk index; the same with a Statistics-only summary; a chunk between
// unchunked messages. (The full foreign-writer matrix is tests/mcap_interop/reader_matrix_test.)
#include <gtest/gtest.h>

#include "mpar/bag/crc32.hpp"
#include "mpar/bag/reader.hpp"
#include "test_util.hpp"

namespace mpar::bag {
namespace {

using Bytes = std::vector<uint8_t>;

void u16(Bytes& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v));
  b.push_back(static_cast<uint8_t>(v >> 8));
}
void u32(Bytes& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void u64(Bytes& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void str(Bytes& b, const std::string& s) {
  u32(b, static_cast<uint32_t>(s.size()));
  b.insert(b.end(), s.begin(), s.end());
}
// opcode, length, body, and 3 padding bytes (fields a later spec version might add) if `pad`.
void record(Bytes& out, uint8_t op, const Bytes& body, bool pad = false) {
  out.push_back(op);
  u64(out, body.size() + (pad ? 3 : 0));
  out.insert(out.end(), body.begin(), body.end());
  if (pad) out.insert(out.end(), {0xAB, 0xCD, 0xEF});
}
Bytes schema_body() {
  Bytes b;
  u16(b, 1);
  str(b, "pkg/msg/T");
  str(b, "ros2msg");
  str(b, "int32 x\n");
  return b;
}
Bytes channel_body(uint16_t id, uint16_t schema, const std::string& topic) {
  Bytes b;
  u16(b, id);
  u16(b, schema);
  str(b, topic);
  str(b, "cdr");
  u32(b, 0);
  return b;
}
Bytes message_body(uint16_t channel, uint32_t seq, uint64_t t) {
  Bytes b;
  u16(b, channel);
  u32(b, seq);
  u64(b, t);
  u64(b, t + 1);
  b.push_back(static_cast<uint8_t>(seq));  // payload: the sequence number
  return b;
}

struct Written {
  uint32_t seq;
  uint64_t t;
};

// Messages outside chunks (a Chunk in the middle if `with_chunk`), then a summary with
// Statistics and, if `summary_defs`, the Schema and Channel records.
Bytes build(const std::vector<Written>& msgs, bool summary_defs, bool with_chunk) {
  Bytes f = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  Bytes h;
  str(h, "ros2");
  str(h, "hand");
  record(f, 0x01, h, true);
  record(f, 0x03, schema_body(), true);
  record(f, 0x04, channel_body(1, 1, "/a"), true);
  record(f, 0x04, channel_body(2, 0, "/raw"), true);  // schemaless
  Statistics st;
  uint32_t chunks = 0;
  for (size_t i = 0; i < msgs.size(); ++i) {
    const uint16_t ch = i % 3 == 0 ? 2 : 1;
    if (with_chunk && i == 2) {  // messages 2 and 3 in one uncompressed chunk, later first
      Bytes recs;
      record(recs, 0x05, message_body(1, msgs[3].seq, msgs[3].t));
      record(recs, 0x05, message_body(1, msgs[2].seq, msgs[2].t));
      Bytes c;
      u64(c, std::min(msgs[2].t, msgs[3].t));
      u64(c, std::max(msgs[2].t, msgs[3].t));
      u64(c, recs.size());
      u32(c, crc32(recs.data(), recs.size()));
      str(c, "");
      u64(c, recs.size());
      c.insert(c.end(), recs.begin(), recs.end());
      record(f, 0x06, c);
      st.channel_message_counts[1] += 2;
      ++chunks;
      ++i;
      continue;
    }
    record(f, 0x05, message_body(ch, msgs[i].seq, msgs[i].t));
    ++st.channel_message_counts[ch];
  }
  Bytes de;
  u32(de, 0);
  record(f, 0x0F, de);
  const uint64_t summary_start = f.size();
  if (summary_defs) {
    record(f, 0x03, schema_body(), true);
    record(f, 0x04, channel_body(1, 1, "/a"), true);
    record(f, 0x04, channel_body(2, 0, "/raw"), true);
  }
  Bytes s;
  u64(s, msgs.size());
  u16(s, 1);
  u32(s, 2);
  u32(s, 0);
  u32(s, 0);
  u32(s, chunks);
  uint64_t lo = UINT64_MAX, hi = 0;
  for (const auto& m : msgs) lo = std::min(lo, m.t), hi = std::max(hi, m.t);
  u64(s, lo);
  u64(s, hi);
  u32(s, static_cast<uint32_t>(st.channel_message_counts.size() * 10));
  for (const auto& [id, n] : st.channel_message_counts) u16(s, id), u64(s, n);
  record(f, 0x0B, s, true);
  f.push_back(0x02);
  u64(f, 20);
  u64(f, summary_start);
  u64(f, 0);
  u32(f, 0);  // summary CRC not stored
  f.insert(f.end(), {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'});
  return f;
}

std::vector<Written> shuffled() {
  // Log times out of file order, with ties (seq 1 and 4 at t=50; seq 0 and 6 at t=70).
  return {{0, 70}, {1, 50}, {2, 90}, {3, 10}, {4, 50}, {5, 30}, {6, 70}, {7, 5}};
}

std::vector<uint32_t> read_seqs(const std::string& path, bool* indexed, Status* st) {
  McapReader r;
  std::vector<uint32_t> seqs;
  *st = r.open(path);
  if (!st->ok()) return seqs;
  *indexed = r.indexed();
  *st = r.read_messages({}, [&](const MessageView& v) {
    EXPECT_EQ(v.size, 1u);
    EXPECT_EQ(v.data[0], v.sequence);
    EXPECT_EQ(v.schema == nullptr, v.channel->topic == "/raw");
    seqs.push_back(v.sequence);
    return true;
  });
  EXPECT_EQ(r.info().message_count, 8u);
  return seqs;
}

// By log time, equal times in file order: t=5 #7, 10 #3, 30 #5, 50 #1 #4, 70 #0 #6, 90 #2.
const std::vector<uint32_t> kOrder = {7, 3, 5, 1, 4, 0, 6, 2};

TEST(ReaderLayout, UnchunkedOutOfOrderWithSummaryButNoChunkIndex) {
  testing::TempDir dir;
  const std::string p = dir.file("loose.mcap");
  testing::write_bytes(p, build(shuffled(), true, false));
  bool indexed = false;
  Status s;
  EXPECT_EQ(read_seqs(p, &indexed, &s), kOrder);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_TRUE(indexed);  // the summary is complete: Statistics, and the definitions are in the file
}

TEST(ReaderLayout, StatisticsOnlySummaryAndAChunkAmongUnchunkedMessages) {
  testing::TempDir dir;
  for (bool defs : {false, true}) {
    const std::string p = dir.file(defs ? "mixed_defs.mcap" : "mixed.mcap");
    testing::write_bytes(p, build(shuffled(), defs, true));
    bool indexed = false;
    Status s;
    EXPECT_EQ(read_seqs(p, &indexed, &s), kOrder) << defs;
    ASSERT_TRUE(s.ok()) << s.to_string();
    // Schema and Channel records are outside chunks, so the walk finds them either way.
    EXPECT_TRUE(indexed);
  }
}

TEST(ReaderLayout, StatisticsCountingFewerMessagesThanTheFileHoldsIsAnError) {
  testing::TempDir dir;
  const std::string p = dir.file("lie.mcap");
  Bytes f = build(shuffled(), true, true);
  // Statistics.message_count and channel 1's count one lower: still self-consistent.
  const std::vector<uint8_t> tail(f.end() - 8 - 29, f.end());
  const uint64_t summary_start = [&] {
    uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | tail[static_cast<size_t>(9 + i)];
    return v;
  }();
  size_t at = summary_start;
  while (f[at] != 0x0B) at += 9 + static_cast<size_t>(f[at + 1] | (f[at + 2] << 8));
  // Body: message_count at 0, ..., the per-channel map's entries from 46 on (channel 1 first,
  // its count at 48): 8 -> 7 messages, 6 -> 5 on channel 1 (4 of them outside the chunk).
  --f[at + 9];
  --f[at + 9 + 48];
  testing::write_bytes(p, f);
  McapReader r;
  ASSERT_TRUE(r.open(p).ok());
  const Status s = r.read_messages({}, [](const MessageView&) { return true; });
  EXPECT_EQ(s.code, ErrorCode::kMalformed) << s.to_string();
}

}  // namespace
}  // namespace mpar::bag
