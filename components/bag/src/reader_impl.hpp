// SPDX-License-Identifier: Apache-2.0
#pragma once
// State McapReader keeps behind its pimpl, and the data-section walk it is built from. Internal
// to mpar_bag.

#include <cstdint>
#include <map>
#include <vector>

#include "chunk_io.hpp"
#include "file_reader.hpp"
#include "mpar/bag/reader.hpp"

namespace mpar::bag {
namespace detail {

/// Consecutive Message records outside chunks, read as one unit (bounded by kLooseRunBytes so
/// that an unchunked file is not read into memory at once).
struct LooseRun {
  uint64_t offset = 0;  ///< first Message record
  uint64_t end = 0;     ///< end of the last one
  uint64_t start_time = 0;
  uint64_t end_time = 0;
};
inline constexpr uint64_t kLooseRunBytes = 4ull << 20;

/// What one pass over the data section's top-level records found.
struct DataWalk {
  std::vector<ChunkIndex> chunks;  ///< from the Chunk headers and the MessageIndex records after them
  std::vector<LooseRun> loose;
  uint64_t loose_messages = 0;
  std::map<uint16_t, uint64_t> loose_channel_counts;
  std::map<uint16_t, Schema> schemas;    ///< top-level Schema records (not those inside chunks)
  std::map<uint16_t, Channel> channels;  ///< top-level Channel records
  std::vector<AttachmentInfo> attachments;
  std::vector<MetadataInfo> metadata;
  uint64_t data_end = 0;  ///< offset of DataEnd (or of the end given)
};

/// Walks the records in [begin, end). With `stop_at_data_end` the walk ends at DataEnd (or a
/// Footer) and fails as truncated if it meets neither; otherwise it must end exactly at `end`.
/// Reads record prefixes and record heads through a small window; chunk bodies are never read.
Status walk_data_section(const FileReader& file, uint64_t begin, uint64_t end, bool stop_at_data_end,
                         uint64_t max_chunk_uncompressed, DataWalk& out);

AttachmentInfo parse_attachment_head(Cursor& c, uint64_t* crc_covered_bytes);
MetadataInfo parse_metadata(Cursor& c);

}  // namespace detail

struct McapReader::Impl {
  detail::FileReader file;
  uint64_t header_end = 0;
  std::vector<detail::LooseRun> loose;
};

/// What the summary section held (all of it optional in the specification).
struct McapReader::Summary {
  bool present = false;
  uint64_t start = 0;
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  bool have_stats = false;
  Statistics stats;
  std::vector<ChunkIndex> chunk_indexes;
};

}  // namespace mpar::bag
