#pragma once
// MCAP reader: indexed reads through the summary (footer -> summary offsets -> chunk indexes ->
// message indexes), or a linear scan when the summary is missing or corrupt. Every malformed
// input gives a Status naming the offset and the rule; lengths are checked against the file
// size and `ReaderOptions` limits before anything is allocated.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mpar/bag/records.hpp"
#include "mpar/bag/status.hpp"

namespace mpar::bag {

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

  /// Checks magic and header, loads the summary or (if missing/corrupt) scans the data section.
  Status open(const std::string& path, const ReaderOptions& options = {});
  void close();

  /// True when reads go through the summary indexes.
  bool indexed() const { return indexed_; }
  /// Why the summary was not used (ok when it was).
  const Status& summary_status() const { return summary_status_; }

  const Header& header() const { return header_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  const Statistics& statistics() const { return stats_; }
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  uint64_t file_size() const { return file_size_; }

  /// Calls `callback` for each message in the filter, in log-time order (ties in file order).
  Status read_messages(const ReadFilter& filter, const MessageCallback& callback);
  BagInfo info() const;

 private:
  struct Impl;
  Status load_summary(uint64_t footer_offset);
  Status linear_scan();
  Status read_indexed(const ReadFilter& filter, const MessageCallback& callback);
  Status read_linear(const ReadFilter& filter, const MessageCallback& callback);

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
  bool unchunked_messages_ = false;
};

}  // namespace mpar::bag
