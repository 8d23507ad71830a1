// SPDX-License-Identifier: Apache-2.0
// Malformed inputs: every one must give a clear error status (offset + rule), never a crash or a
// huge allocation. Also built as bag_corrupt_asan_test under ASan + UBSan.
#include <gtest/gtest.h>

#include <random>

#include "mpar/bag/reader.hpp"
#include "mpar/bag/recover.hpp"
#include "test_util.hpp"

namespace mpar::bag {
namespace {

using Bytes = std::vector<uint8_t>;

void store64(Bytes& b, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
}

// Opens and reads everything; returns the first failing status (ok if none) and the count read.
Status open_and_read(const std::string& path, const ReaderOptions& o, uint64_t* count = nullptr) {
  McapReader r;
  Status s = r.open(path, o);
  if (!s.ok()) return s;
  uint64_t n = 0;
  s = r.read_messages({}, [&](const MessageView& v) {
    n += v.size > 0 ? 1 : 1;
    return true;
  });
  if (count != nullptr) *count = n;
  return s;
}

struct Fixture {
  testing::TempDir dir;
  std::string path;
  std::vector<testing::Msg> msgs;
  Bytes bytes;
  std::vector<ChunkIndex> chunks;
  uint64_t data_end = 0;  // offset of the DataEnd record
  explicit Fixture(Compression c, int n = 120) {
    path = dir.file("good.mcap");
    msgs = testing::write_test_bag(path, c, 2048, n);
    bytes = testing::read_bytes(path);
    McapReader r;
    EXPECT_TRUE(r.open(path).ok());
    chunks = r.chunk_indexes();
    const auto& last = chunks.back();
    data_end = last.chunk_start_offset + last.chunk_length + last.message_index_length;
  }
  std::string write_variant(const Bytes& b, const std::string& name) const {
    const std::string p = dir.file(name);
    testing::write_bytes(p, b);
    return p;
  }
};

TEST(Corrupt, TruncatedAtEveryOffsetNeverCrashes) {
  Fixture fx(Compression::kZstd, 60);
  ASSERT_EQ(fx.bytes[fx.data_end], 0x0F);
  const std::string p = fx.dir.file("cut.mcap");
  size_t errors = 0;
  std::vector<size_t> cuts;
  for (size_t cut = 0; cut < fx.bytes.size(); ++cut) {
    const bool near_edge =
        cut < 200 || (cut + 200 > fx.data_end && cut < fx.data_end + 200) || cut + 100 > fx.bytes.size();
    if (near_edge || cut % 31 == 0) cuts.push_back(cut);
  }
  for (size_t cut : cuts) {
    testing::write_bytes(p, Bytes(fx.bytes.begin(), fx.bytes.begin() + static_cast<long>(cut)));
    for (bool use_summary : {true, false}) {
      ReaderOptions o;
      o.use_summary = use_summary;
      uint64_t n = 0;
      const Status s = open_and_read(p, o, &n);
      if (cut < fx.data_end + 13) {
        // The data section itself is cut: the reader must refuse, naming the place.
        ASSERT_FALSE(s.ok()) << "cut at " << cut;
        EXPECT_TRUE(s.code == ErrorCode::kTruncated || s.code == ErrorCode::kBadMagic) << s.to_string();
        EXPECT_FALSE(s.message.empty());
        EXPECT_LE(s.offset, cut);
        ++errors;
      } else {
        // Only the summary is cut: the linear scan recovers every message.
        ASSERT_TRUE(s.ok()) << "cut at " << cut << ": " << s.to_string();
        EXPECT_EQ(n, fx.msgs.size());
      }
    }
  }
  EXPECT_GT(errors, 0u);
}

TEST(Corrupt, TruncatedBagIsRecoverableButNotReadable) {
  Fixture fx(Compression::kLz4, 120);
  const auto& c = fx.chunks[3];
  const uint64_t cut = c.chunk_start_offset + c.chunk_length / 2;  // inside chunk 3
  const std::string p = fx.write_variant(Bytes(fx.bytes.begin(), fx.bytes.begin() + static_cast<long>(cut)), "t.mcap");
  McapReader r;
  const Status s = r.open(p);
  ASSERT_EQ(s.code, ErrorCode::kTruncated) << s.to_string();
  EXPECT_EQ(s.offset, c.chunk_start_offset);
  EXPECT_NE(s.message.find("Chunk record declares length"), std::string::npos) << s.message;
}

TEST(Corrupt, FlippedByteInUncompressedChunkIsCrcError) {
  Fixture fx(Compression::kNone);
  const auto& c = fx.chunks[2];
  Bytes b = fx.bytes;
  b[c.chunk_start_offset + c.chunk_length - 5] ^= 0x01;  // inside the last message's payload
  const std::string p = fx.write_variant(b, "flip.mcap");
  for (bool use_summary : {true, false}) {
    ReaderOptions o;
    o.use_summary = use_summary;
    const Status s = open_and_read(p, o);
    ASSERT_EQ(s.code, ErrorCode::kCrcMismatch) << s.to_string();
    EXPECT_EQ(s.offset, c.chunk_start_offset);
    EXPECT_NE(s.message.find("uncompressed_crc"), std::string::npos);
  }
  // With CRC checks off the (wrong) bytes are delivered: proof the CRC is what caught it.
  ReaderOptions no_crc;
  no_crc.verify_crcs = false;
  EXPECT_TRUE(open_and_read(p, no_crc).ok());
}

TEST(Corrupt, FlippedByteInCompressedChunkIsAnError) {
  for (Compression comp : {Compression::kZstd, Compression::kLz4}) {
    Fixture fx(comp);
    const auto& c = fx.chunks[1];
    for (uint64_t k : {uint64_t{60}, c.chunk_length / 2, c.chunk_length - 3}) {
      Bytes b = fx.bytes;
      b[c.chunk_start_offset + k] ^= 0x10;
      const std::string p = fx.write_variant(b, "z.mcap");
      const Status s = open_and_read(p, ReaderOptions{});
      ASSERT_FALSE(s.ok()) << compression_name(comp) << " k=" << k;
      EXPECT_TRUE(s.code == ErrorCode::kCrcMismatch || s.code == ErrorCode::kMalformed) << s.to_string();
      EXPECT_EQ(s.offset, c.chunk_start_offset) << s.to_string();
    }
  }
}

TEST(Corrupt, GarbageRecordIsMalformed) {
  Fixture fx(Compression::kZstd);
  const auto& c = fx.chunks[4];
  Bytes b = fx.bytes;
  std::mt19937 rng(7);
  for (uint64_t i = 0; i < 64; ++i) b[c.chunk_start_offset + i] = static_cast<uint8_t>(rng());
  b[c.chunk_start_offset] = 0x42;  // a reserved opcode
  const std::string p = fx.write_variant(b, "g.mcap");
  ReaderOptions lin;
  lin.use_summary = false;
  Status s = open_and_read(p, lin);
  ASSERT_EQ(s.code, ErrorCode::kMalformed) << s.to_string();
  EXPECT_EQ(s.offset, c.chunk_start_offset);
  EXPECT_NE(s.message.find("reserved"), std::string::npos);
  // Through the index the ChunkIndex points at the garbage: also an error, not a crash.
  s = open_and_read(p, ReaderOptions{});
  EXPECT_FALSE(s.ok());
}

TEST(Corrupt, AbsurdLengthsAreRejectedWithoutAllocating) {
  Fixture fx(Compression::kZstd);
  const auto& c = fx.chunks[0];
  {
    Bytes b = fx.bytes;
    store64(b, c.chunk_start_offset + 1, 1ull << 62);  // chunk record length
    const std::string p = fx.write_variant(b, "len.mcap");
    ReaderOptions lin;
    lin.use_summary = false;
    const Status s = open_and_read(p, lin);
    ASSERT_EQ(s.code, ErrorCode::kTruncated) << s.to_string();
    EXPECT_EQ(s.offset, c.chunk_start_offset);
    EXPECT_FALSE(open_and_read(p, ReaderOptions{}).ok());
  }
  {
    Bytes b = fx.bytes;
    store64(b, c.chunk_start_offset + 9 + 16, 1ull << 40);  // uncompressed_size: 1 TiB
    const std::string p = fx.write_variant(b, "usize.mcap");
    const Status s = open_and_read(p, ReaderOptions{});
    ASSERT_EQ(s.code, ErrorCode::kLimit) << s.to_string();
    EXPECT_EQ(s.offset, c.chunk_start_offset);
  }
  {
    Bytes b = fx.bytes;
    // records length field (after start, end, usize, crc, compression "zstd")
    store64(b, c.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + 4, UINT64_MAX - 3);
    const std::string p = fx.write_variant(b, "rlen.mcap");
    const Status s = open_and_read(p, ReaderOptions{});
    ASSERT_EQ(s.code, ErrorCode::kTruncated) << s.to_string();
  }
  {
    Bytes b = fx.bytes;
    store64(b, 9, UINT64_MAX);  // header length
    const std::string p = fx.write_variant(b, "hlen.mcap");
    EXPECT_EQ(open_and_read(p, ReaderOptions{}).code, ErrorCode::kTruncated);
  }
  {
    Bytes b = fx.bytes;
    const size_t footer = b.size() - 8 - 29;
    store64(b, footer + 9, b.size() * 3);  // summary_start beyond the file
    const std::string p = fx.write_variant(b, "foot.mcap");
    McapReader r;
    ASSERT_TRUE(r.open(p).ok());  // summary rejected, linear scan works
    EXPECT_FALSE(r.indexed());
    EXPECT_NE(r.summary_status().message.find("summary_start"), std::string::npos);
  }
}

TEST(Corrupt, BadMagicAndTinyFiles) {
  Fixture fx(Compression::kNone, 10);
  Bytes b = fx.bytes;
  b[1] = 'X';
  EXPECT_EQ(open_and_read(fx.write_variant(b, "m.mcap"), ReaderOptions{}).code, ErrorCode::kBadMagic);
  EXPECT_EQ(open_and_read(fx.write_variant({}, "e.mcap"), ReaderOptions{}).code, ErrorCode::kBadMagic);
  EXPECT_EQ(open_and_read(fx.write_variant({0x89, 'M', 'C'}, "3.mcap"), ReaderOptions{}).code, ErrorCode::kBadMagic);
  const Status s = open_and_read(fx.dir.file("missing.mcap"), ReaderOptions{});
  EXPECT_EQ(s.code, ErrorCode::kIo);
  EXPECT_NE(s.message.find("missing.mcap"), std::string::npos);
  Bytes h(fx.bytes.begin(), fx.bytes.begin() + 8);
  h.push_back(0x03);  // first record not a Header
  h.insert(h.end(), 8, 0);
  EXPECT_EQ(open_and_read(fx.write_variant(h, "h.mcap"), ReaderOptions{}).code, ErrorCode::kMalformed);
}

TEST(Corrupt, RandomMutationsNeverCrash) {
  Fixture fx(Compression::kZstd, 40);
  std::mt19937 rng(1234);
  const std::string p = fx.dir.file("mut.mcap");
  const std::string out = fx.dir.file("rec.mcap");
  int failures = 0;
  for (int iter = 0; iter < 400; ++iter) {
    Bytes b = fx.bytes;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % b.size();
      switch (rng() % 3) {
        case 0: b[at] ^= static_cast<uint8_t>(1u << (rng() % 8)); break;
        case 1: b[at] = static_cast<uint8_t>(rng()); break;
        default:
          if (at + 8 <= b.size()) store64(b, at, rng() % 2 != 0u ? UINT64_MAX : rng());
          break;
      }
    }
    testing::write_bytes(p, b);
    for (bool use_summary : {true, false}) {
      ReaderOptions o;
      o.use_summary = use_summary;
      o.max_chunk_uncompressed_bytes = 1u << 24;
      const Status s = open_and_read(p, o);
      if (!s.ok()) {
        ++failures;
        EXPECT_FALSE(s.message.empty());
      }
    }
    (void)recover(p, out);  // must not crash either
  }
  EXPECT_GT(failures, 100);
}

}  // namespace
}  // namespace mpar::bag
