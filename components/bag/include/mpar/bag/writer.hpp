// SPDX-License-Identifier: Apache-2.0
#pragma once
// MCAP writer in rosbag2's layout: chunked, indexed, crash-tolerant (every completed chunk and its
// message indexes are flushed to the kernel before the next chunk starts).

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mpar/bag/records.hpp"
#include "mpar/bag/status.hpp"

namespace mpar::bag {

enum class Compression { kNone, kZstd, kLz4 };

/// "", "zstd" or "lz4": the names MCAP stores in Chunk records.
const char* compression_name(Compression compression);

struct WriterOptions {
  std::string profile = "ros2";
  std::string library = "mpar-bag 0.1.0";
  Compression compression = Compression::kZstd;
  /// zstd: -7..19 (negative = zstd's fast levels); lz4: ignored.
  int compression_level = 1;
  /// zstd worker threads compressing each chunk in parallel (0 = in the calling thread).
  int compression_threads = 0;
  /// A chunk is closed once its uncompressed records reach this size.
  uint64_t chunk_size_bytes = 4ull * 1024 * 1024;
  /// Compute the Data End CRC over the whole data section (costs one extra CRC pass).
  bool compute_data_crc = true;
  /// Compress, write and flush full chunks on a background thread, so write() only copies.
  /// I/O errors then surface on a later call (write/flush_chunk/close).
  bool background_thread = false;
  /// Full chunks waiting for the background thread before write() blocks (back-pressure).
  int max_queued_chunks = 2;

  /// Throws std::invalid_argument listing every violated rule.
  void validate() const;
};

/// Not thread-safe: one thread calls all methods (with background_thread, the writer's own
/// worker does the file output).
class McapWriter {
 public:
  McapWriter();
  ~McapWriter();  ///< closes the file if still open (errors are then lost: call close()).
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Creates/truncates `path` and writes magic + Header. Invalid options throw; I/O errors return.
  Status open(const std::string& path, const WriterOptions& options = {});

  /// Writes a Schema record (outside chunks, so it survives a crash). Ids start at 1.
  Result<uint16_t> add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Writes a Channel record. schema_id 0 means "no schema". Ids start at 0.
  Result<uint16_t> add_channel(const std::string& topic, uint16_t schema_id, const std::string& message_encoding,
                               const std::map<std::string, std::string>& metadata);

  /// Appends one message to the open chunk; closes the chunk when it is full.
  Status write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
               const uint8_t* data, size_t size);
  Status write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
               const std::vector<uint8_t>& data) {
    return write(channel_id, sequence, log_time_ns, publish_time_ns, data.data(), data.size());
  }

  /// Writes a Metadata record (outside chunks) and indexes it in the summary (MetadataIndex, and
  /// Statistics.metadata_count). An empty name is kInvalidArgument.
  Status write_metadata(const std::string& name, const std::map<std::string, std::string>& metadata);

  /// Schemas and channels added so far, in id order.
  const std::vector<Schema>& schemas() const;
  const std::vector<Channel>& channels() const;

  /// Closes the open chunk now (normally done by size and by close()).
  Status flush_chunk();

  /// Writes the last chunk, Data End, the summary, Footer and magic, then closes the file.
  Status close();

  bool is_open() const;
  /// Message statistics of everything passed to write() so far (chunk_count: see below).
  const Statistics& statistics() const { return stats_; }
  /// Chunks written and flushed to the kernel so far (survive a SIGKILL of this process).
  uint32_t completed_chunks() const;
  /// Messages inside those completed chunks.
  uint64_t completed_messages() const;
  uint64_t bytes_written() const;

 private:
  struct Impl;
  Status fail(Status status);

  WriterOptions options_;
  Statistics stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpar::bag
