// SPDX-License-Identifier: Apache-2.0
#pragma once
// MCAP reader. `open` walks the data section's top-level records (record prefixes and small
// record heads only, never chunk contents) and takes schemas, channels, statistics and chunk
// indexes from the summary when the summary is consistent with that walk and complete; what the
// summary lacks (it is optional in the specification) is rebuilt by scanning the data section,
// chunk contents included. A file never reads as fewer messages than it holds without an error.
// Every malformed input gives a Status naming the offset and the rule; lengths are checked
// against the file size and `ReaderOptions` limits before anything is allocated.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mpar/bag/records.hpp"
#include "mpar/bag/status.hpp"

namespace mpar::bag {
namespace detail {
struct DataWalk;
}

struct ReaderOptions {
  /// Largest decompressed chunk accepted (guards against absurd uncompressed_size fields).
  uint64_t max_chunk_uncompressed_bytes = 1ull << 30;
  /// Verify chunk data CRCs and the footer's summary CRC (a zero CRC means "not stored").
  bool verify_crcs = true;
  /// Use the summary when it is valid; false forces the linear scan.
  bool use_summary = true;

  void validate() const;  ///< throws std::invalid_argument
};

/// Half-open log-time window [start_time_ns, end_time_ns) and a topic list (empty = all).
struct ReadFilter {
  uint64_t start_time_ns = 0;
  uint64_t end_time_ns = UINT64_MAX;
  std::vector<std::string> topics;
};

/// A message handed to the read callback; `data` is valid only during the call.
struct MessageView {
  const Channel* channel = nullptr;
  const Schema* schema = nullptr;  ///< nullptr when schema_id is 0
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

/// An Attachment record found in the data section (its data is read by `read_attachment`).
struct AttachmentInfo {
  uint64_t offset = 0;  ///< file offset of the Attachment record
  uint64_t length = 0;  ///< whole record incl. opcode and length prefix
  uint64_t log_time_ns = 0;
  uint64_t create_time_ns = 0;
  std::string name;
  std::string media_type;
  uint64_t data_size = 0;
};

/// A Metadata record found in the data section.
struct MetadataInfo {
  uint64_t offset = 0;  ///< file offset of the Metadata record
  std::string name;
  std::map<std::string, std::string> metadata;
};

/// Return false to stop reading early.
using MessageCallback = std::function<bool(const MessageView&)>;

struct TopicInfo {
  std::string topic;
  std::string type;                  ///< schema name, e.g. sensor_msgs/msg/Image
  std::string serialization_format;  ///< channel message encoding, e.g. cdr
  uint64_t message_count = 0;
};

/// What `ros2 bag info` prints.
struct BagInfo {
  uint64_t file_size_bytes = 0;
  std::string profile;
  std::string library;
  uint64_t message_count = 0;
  uint64_t start_time_ns = 0;
  uint64_t end_time_ns = 0;
  uint64_t duration_ns = 0;
  uint32_t chunk_count = 0;
  std::vector<std::string> compression;  ///< distinct chunk compressions ("" shown as none)
  bool indexed = false;                  ///< summary used (false: linear scan)
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  std::vector<TopicInfo> topics;
};

/// Formats like `ros2 bag info`.
std::string format_info(const BagInfo& info);

class McapReader {
 public:
  McapReader();
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  /// Checks magic and header, walks the data section's records, uses the summary where it is
  /// complete and consistent with them, and scans chunk contents for what it lacks.
  Status open(const std::string& path, const ReaderOptions& options = {});
  void close();

  /// True when the summary (checked against the data section) gave schemas, channels and
  /// statistics; false when they were rebuilt by scanning the chunks' contents.
  bool indexed() const { return indexed_; }
  /// Why the summary was not used (ok when it was; kIncomplete when it lacks records).
  const Status& summary_status() const { return summary_status_; }

  const Header& header() const { return header_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  const Statistics& statistics() const { return stats_; }
  /// One per Chunk record of the data section, in file order (message_index_offsets from the
  /// MessageIndex records that follow each chunk; empty when it has none).
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  /// Attachment and Metadata records of the data section, in file order.
  const std::vector<AttachmentInfo>& attachments() const { return attachments_; }
  const std::vector<MetadataInfo>& metadata() const { return metadata_; }
  uint64_t file_size() const { return file_size_; }

  /// Calls `callback` for each message in the filter, in log-time order (equal log times in
  /// file order), across chunks, within chunks and outside chunks. Chunks and runs of unchunked
  /// messages whose time ranges overlap are held in memory together.
  Status read_messages(const ReadFilter& filter, const MessageCallback& callback);
  /// Reads an attachment's data, checking its CRC (when stored and `verify_crcs`).
  Status read_attachment(const AttachmentInfo& attachment, std::vector<uint8_t>& data) const;
  BagInfo info() const;

 private:
  struct Impl;
  struct Summary;
  Status load_summary(uint64_t footer_offset, Summary& summary);
  Status merge_summary(const Summary& summary, const detail::DataWalk& walk);
  Status scan_chunk_contents(const detail::DataWalk& walk, const Summary* summary);

  ReaderOptions options_;
  std::unique_ptr<Impl> impl_;
  uint64_t file_size_ = 0;
  uint64_t data_end_ = 0;  ///< end of the data section (summary start, or the Data End record)
  bool indexed_ = false;
  Status summary_status_;
  Header header_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<AttachmentInfo> attachments_;
  std::vector<MetadataInfo> metadata_;
};

}  // namespace mpar::bag
