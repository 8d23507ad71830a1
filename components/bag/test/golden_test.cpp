// SPDX-License-Identifier: Apache-2.0
// Byte-level golden files worked out by hand from the MCAP specification.
#include <gtest/gtest.h>

#include "mpar/bag/crc32.hpp"
#include "mpar/bag/reader.hpp"
#include "mpar/bag/writer.hpp"
#include "test_util.hpp"

namespace mpar::bag {
namespace {

using Bytes = std::vector<uint8_t>;

void u64(Bytes& b, uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void u32(Bytes& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

TEST(Golden, EmptyBagEveryByte) {
  testing::TempDir dir;
  const std::string path = dir.file("empty.mcap");
  McapWriter w;
  WriterOptions o;
  o.library = "x";
  o.compression = Compression::kNone;
  ASSERT_TRUE(w.open(path, o).ok());
  ASSERT_TRUE(w.close().ok());

  Bytes e = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};  // [0, 8) magic
  e.push_back(0x01);                                      // Header opcode
  u64(e, 13);                                             // 4+4 "ros2", 4+1 "x"
  u32(e, 4);
  e.insert(e.end(), {'r', 'o', 's', '2'});
  u32(e, 1);
  e.push_back('x');  // ends at 30
  ASSERT_EQ(e.size(), 30u);
  const uint32_t data_crc = crc32(e.data(), e.size());
  e.push_back(0x0F);  // DataEnd
  u64(e, 4);
  u32(e, data_crc);          // ends at 43
  e.push_back(0x0B);         // Statistics, all zero
  u64(e, 46);                // 8+2+4+4+4+4+8+8+4
  e.insert(e.end(), 46, 0);  // ends at 98
  e.push_back(0x0E);         // SummaryOffset
  u64(e, 17);
  e.push_back(0x0B);
  u64(e, 43);
  u64(e, 55);         // ends at 124
  e.push_back(0x02);  // Footer
  u64(e, 20);
  u64(e, 43);  // summary_start
  u64(e, 98);  // summary_offset_start
  ASSERT_EQ(e.size(), 149u);
  u32(e, crc32(e.data() + 43, 149 - 43));  // summary_crc
  e.insert(e.end(), {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'});
  ASSERT_EQ(e.size(), 161u);

  EXPECT_EQ(testing::read_bytes(path), e);

  McapReader r;
  ASSERT_TRUE(r.open(path).ok());
  EXPECT_TRUE(r.indexed());
  EXPECT_EQ(r.header().profile, "ros2");
  EXPECT_EQ(r.header().library, "x");
  EXPECT_EQ(r.statistics().message_count, 0u);
}

TEST(Golden, OneMessageUncompressedChunk) {
  testing::TempDir dir;
  const std::string path = dir.file("one.mcap");
  McapWriter w;
  WriterOptions o;
  o.library = "x";
  o.compression = Compression::kNone;
  ASSERT_TRUE(w.open(path, o).ok());
  const auto s = w.add_schema("a/msg/B", "ros2msg", "int32 v\n");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.value, 1);
  const auto c = w.add_channel("/t", s.value, "cdr", {{"k", "v"}});
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.value, 0);
  const Bytes payload = {0xAA, 0xBB, 0xCC};
  ASSERT_TRUE(w.write(c.value, 7, 0x0102030405060708ull, 0x1112131415161718ull, payload).ok());
  ASSERT_TRUE(w.close().ok());
  const Bytes f = testing::read_bytes(path);

  Bytes e(f.begin(), f.begin() + 30);  // magic + header as in EmptyBagEveryByte
  // Schema: id u16, name, encoding, data (uint32-prefixed)
  e.push_back(0x03);
  u64(e, 2 + 4 + 7 + 4 + 7 + 4 + 8);
  e.insert(e.end(), {0x01, 0x00});
  u32(e, 7);
  e.insert(e.end(), {'a', '/', 'm', 's', 'g', '/', 'B'});
  u32(e, 7);
  e.insert(e.end(), {'r', 'o', 's', '2', 'm', 's', 'g'});
  u32(e, 8);
  e.insert(e.end(), {'i', 'n', 't', '3', '2', ' ', 'v', '\n'});
  // Channel: id, schema_id, topic, message_encoding, map<string,string> (byte length prefix)
  e.push_back(0x04);
  u64(e, 2 + 2 + 4 + 2 + 4 + 3 + 4 + (4 + 1 + 4 + 1));
  e.insert(e.end(), {0x00, 0x00, 0x01, 0x00});
  u32(e, 2);
  e.insert(e.end(), {'/', 't'});
  u32(e, 3);
  e.insert(e.end(), {'c', 'd', 'r'});
  u32(e, 10);
  u32(e, 1);
  e.push_back('k');
  u32(e, 1);
  e.push_back('v');
  const size_t chunk_at = e.size();
  // Message record, as it sits inside the chunk
  Bytes m = {0x05};
  u64(m, 2 + 4 + 8 + 8 + 3);
  m.insert(m.end(), {0x00, 0x00, 0x07, 0x00, 0x00, 0x00});
  u64(m, 0x0102030405060708ull);
  u64(m, 0x1112131415161718ull);
  m.insert(m.end(), payload.begin(), payload.end());
  // Chunk: start, end, uncompressed_size, crc, compression "", records (uint64-prefixed)
  e.push_back(0x06);
  u64(e, 8 + 8 + 8 + 4 + 4 + 0 + 8 + m.size());
  u64(e, 0x0102030405060708ull);
  u64(e, 0x0102030405060708ull);
  u64(e, m.size());
  u32(e, crc32(m.data(), m.size()));
  u32(e, 0);
  u64(e, m.size());
  e.insert(e.end(), m.begin(), m.end());
  // MessageIndex for channel 0: one (log_time, offset 0) entry
  e.push_back(0x07);
  u64(e, 2 + 4 + 16);
  e.insert(e.end(), {0x00, 0x00});
  u32(e, 16);
  u64(e, 0x0102030405060708ull);
  u64(e, 0);
  ASSERT_GE(f.size(), e.size());
  EXPECT_EQ(Bytes(f.begin(), f.begin() + static_cast<long>(e.size())), e);
  EXPECT_EQ(f[e.size()], 0x0F) << "DataEnd follows the last message index";

  McapReader r;
  ASSERT_TRUE(r.open(path).ok());
  ASSERT_EQ(r.chunk_indexes().size(), 1u);
  EXPECT_EQ(r.chunk_indexes()[0].chunk_start_offset, chunk_at);
  EXPECT_EQ(r.chunk_indexes()[0].message_index_offsets.at(0), chunk_at + 9 + 8 + 8 + 8 + 4 + 4 + 8 + m.size());
}

}  // namespace
}  // namespace mpar::bag
