// SPDX-License-Identifier: Apache-2.0
#pragma once
// Chunk compression: zstd frames and LZ4 frames (the formats MCAP names "zstd" and "lz4").

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mpar/bag/status.hpp"
#include "mpar/bag/writer.hpp"

namespace mpar::bag::detail {

/// Holds reusable compression contexts.
class Compressor {
 public:
  /// `threads` > 0: zstd compresses each buffer with that many worker threads.
  Compressor(Compression compression, int level, int threads);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  /// Replaces `out` with the compressed form of [src, src+size).
  Status compress(const uint8_t* src, size_t size, std::vector<uint8_t>& out);

 private:
  struct Contexts;
  Compression compression_;
  int level_;
  std::unique_ptr<Contexts> ctx_;
};

/// Decompresses exactly `uncompressed_size` bytes; any other outcome is an error at `offset`.
Status decompress(const std::string& compression, const uint8_t* src, size_t size, uint64_t uncompressed_size,
                  std::vector<uint8_t>& out, uint64_t offset);

}  // namespace mpar::bag::detail
