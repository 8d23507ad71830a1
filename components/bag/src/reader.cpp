// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/reader.hpp"

#include <algorithm>
#include <stdexcept>

#include "chunk_io.hpp"
#include "mpar/bag/crc32.hpp"
#include "reader_impl.hpp"

namespace mpar::bag {

using detail::Bytes;
using detail::Cursor;
using detail::kRecordPrefix;

void ReaderOptions::validate() const {
  if (max_chunk_uncompressed_bytes == 0) {
    throw std::invalid_argument("mpar::bag::ReaderOptions: max_chunk_uncompressed_bytes must be > 0");
  }
}

McapReader::McapReader() : impl_(std::make_unique<Impl>()) {}
McapReader::~McapReader() = default;

void McapReader::close() {
  impl_->file.close();
  impl_->header_end = 0;
  file_size_ = 0;
  data_end_ = 0;
  indexed_ = false;
  summary_status_ = {};
  header_ = {};
  schemas_.clear();
  channels_.clear();
  stats_ = {};
  chunk_indexes_.clear();
  attachments_.clear();
  metadata_.clear();
  impl_->loose.clear();
}

Status McapReader::open(const std::string& path, const ReaderOptions& options) {
  close();
  options.validate();
  options_ = options;
  auto& file = impl_->file;
  Status s = file.open(path);
  if (!s.ok()) return s;
  file_size_ = file.size();

  Bytes b;
  if (file_size_ < kMagic.size()) {
    return Status::error(ErrorCode::kBadMagic, 0,
                         "file is " + std::to_string(file_size_) + " bytes, shorter than the 8-byte MCAP magic");
  }
  s = file.read(0, kMagic.size(), b, "magic");
  if (!s.ok()) return s;
  if (!std::equal(kMagic.begin(), kMagic.end(), b.begin())) {
    return Status::error(ErrorCode::kBadMagic, 0, "file does not start with the MCAP magic 89 4D 43 41 50 30 0D 0A");
  }
  detail::RecordPrefix p;
  s = detail::read_record_prefix(file, kMagic.size(), file_size_, p);
  if (!s.ok()) return s;
  if (p.opcode != static_cast<uint8_t>(Opcode::kHeader)) {
    return Status::error(
        ErrorCode::kMalformed, p.offset,
        std::string("the first record after the magic must be a Header, found ") + detail::opcode_name(p.opcode));
  }
  s = file.read(p.offset + kRecordPrefix, p.length, b, "Header record");
  if (!s.ok()) return s;
  {
    Cursor c(b.data(), b.size(), p.offset + kRecordPrefix, "Header");
    header_ = detail::parse_header(c);
    if (!c.ok()) return c.status();
  }
  impl_->header_end = p.end();

  Summary summary;
  if (!options_.use_summary) {
    summary_status_ = Status::error(ErrorCode::kInvalidArgument, 0, "summary disabled by ReaderOptions");
  } else {
    const uint64_t tail = detail::kFooterRecord + kMagic.size();
    if (file_size_ < impl_->header_end + tail) {
      summary_status_ = Status::error(ErrorCode::kTruncated, file_size_, "file too short for Footer + magic");
    } else {
      summary_status_ = load_summary(file_size_ - tail, summary);
    }
  }
  // The summary, when usable, says where the data section ends; without it the walk looks for
  // DataEnd and reports a file that has none as truncated.
  const bool with_summary = summary_status_.ok();
  detail::DataWalk walk;
  s = detail::walk_data_section(file, impl_->header_end, with_summary ? summary.start : file_size_, !with_summary,
                                options_.max_chunk_uncompressed_bytes, walk);
  if (!s.ok()) {
    if (!with_summary) s.message += " (summary: " + summary_status_.to_string() + ")";
    return s;
  }
  data_end_ = walk.data_end;
  chunk_indexes_ = walk.chunks;
  impl_->loose = walk.loose;
  attachments_ = walk.attachments;
  metadata_ = walk.metadata;
  if (with_summary) {
    summary_status_ = merge_summary(summary, walk);
    if (summary_status_.ok()) {
      indexed_ = true;
      return {};
    }
  }
  // A summary that parsed (even if incomplete) still defines schemas and channels, e.g. those
  // without messages that exist nowhere else.
  return scan_chunk_contents(walk, with_summary ? &summary : nullptr);
}

// Parses the summary section: every record is checked for structure (a damaged summary is not
// used at all), none is required — what is missing is decided by merge_summary.
Status McapReader::load_summary(uint64_t footer_offset, Summary& out) {
  auto& file = impl_->file;
  Bytes b;
  Status s = file.read(footer_offset, detail::kFooterRecord + kMagic.size(), b, "Footer + magic");
  if (!s.ok()) return s;
  if (!std::equal(kMagic.begin(), kMagic.end(), b.begin() + static_cast<long>(detail::kFooterRecord))) {
    return Status::error(ErrorCode::kBadMagic, footer_offset + detail::kFooterRecord,
                         "file does not end with the MCAP magic (summary missing or file truncated)");
  }
  if (b[0] != static_cast<uint8_t>(Opcode::kFooter) || detail::load_u64(b.data() + 1) != detail::kFooterBody) {
    return Status::error(ErrorCode::kMalformed, footer_offset,
                         "the record before the trailing magic must be a Footer of length 20");
  }
  Cursor fc(b.data() + kRecordPrefix, detail::kFooterBody, footer_offset + kRecordPrefix, "Footer");
  const Footer footer = detail::parse_footer(fc);
  if (footer.summary_start == 0) {
    return Status::error(ErrorCode::kIncomplete, footer_offset, "Footer says the file has no summary section");
  }
  if (footer.summary_start < impl_->header_end || footer.summary_start > footer_offset) {
    return Status::error(
        ErrorCode::kMalformed, footer_offset,
        "Footer summary_start " + std::to_string(footer.summary_start) + " is outside [end of Header, Footer]");
  }
  if (footer.summary_offset_start != 0 &&
      (footer.summary_offset_start < footer.summary_start || footer.summary_offset_start > footer_offset)) {
    return Status::error(ErrorCode::kMalformed, footer_offset,
                         "Footer summary_offset_start is outside [summary_start, Footer]");
  }
  // Summary bytes through the Footer's summary_offset_start field (what summary_crc covers).
  const uint64_t crc_len = footer_offset - footer.summary_start + kRecordPrefix + 16;
  Bytes sum;
  s = file.read(footer.summary_start, crc_len, sum, "summary section");
  if (!s.ok()) return s;
  if (options_.verify_crcs && footer.summary_crc != 0) {
    const uint32_t crc = crc32(sum.data(), sum.size());
    if (crc != footer.summary_crc) {
      return Status::error(ErrorCode::kCrcMismatch, footer_offset,
                           "Footer summary_crc " + std::to_string(footer.summary_crc) +
                               " does not match the summary section (" + std::to_string(crc) + ")");
    }
  }
  const size_t sum_len = static_cast<size_t>(footer_offset - footer.summary_start);
  std::map<uint64_t, uint8_t> record_at;  // summary record offsets, for the SummaryOffset checks
  std::vector<SummaryOffset> groups;
  size_t pos = 0;
  while (pos < sum_len) {
    const uint64_t off = footer.summary_start + pos;
    if (sum_len - pos < kRecordPrefix) {
      return Status::error(ErrorCode::kTruncated, off, "summary record prefix cut off");
    }
    const uint8_t op = sum[pos];
    const uint64_t len = detail::load_u64(sum.data() + pos + 1);
    if (len > sum_len - pos - kRecordPrefix) {
      return Status::error(ErrorCode::kTruncated, off,
                           std::string("summary ") + detail::opcode_name(op) + " record length " + std::to_string(len) +
                               " runs past the Footer");
    }
    if (!detail::opcode_allowed(op)) {
      return Status::error(ErrorCode::kMalformed, off, "reserved opcode " + std::to_string(op) + " in summary");
    }
    record_at[off] = op;
    Cursor c(sum.data() + pos + kRecordPrefix, static_cast<size_t>(len), off + kRecordPrefix, detail::opcode_name(op));
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        Schema x = detail::parse_schema(c);
        if (c.ok() && x.id != 0) out.schemas[x.id] = std::move(x);
        break;
      }
      case Opcode::kChannel: {
        Channel x = detail::parse_channel(c);
        if (c.ok()) out.channels[x.id] = std::move(x);
        break;
      }
      case Opcode::kStatistics:
        out.stats = detail::parse_statistics(c);
        out.have_stats = true;
        break;
      case Opcode::kChunkIndex: {
        ChunkIndex ci = detail::parse_chunk_index(c);
        if (!c.ok()) break;
        const uint64_t chunk_end = ci.chunk_start_offset + ci.chunk_length;
        if (ci.chunk_start_offset < impl_->header_end || ci.chunk_length < kRecordPrefix ||
            chunk_end < ci.chunk_start_offset || chunk_end > footer.summary_start ||
            ci.message_index_length > footer.summary_start - chunk_end) {
          return Status::error(ErrorCode::kMalformed, off,
                               "ChunkIndex points outside the data section (chunk_start_offset " +
                                   std::to_string(ci.chunk_start_offset) + ", chunk_length " +
                                   std::to_string(ci.chunk_length) + ")");
        }
        out.chunk_indexes.push_back(std::move(ci));
        break;
      }
      case Opcode::kSummaryOffset: groups.push_back(detail::parse_summary_offset(c)); break;
      default: break;  // attachment/metadata indexes: the data-section walk finds those records itself
    }
    if (!c.ok()) return c.status();
    pos += static_cast<size_t>(kRecordPrefix + len);
  }
  // Summary offsets must each frame a run of whole records of their opcode.
  for (const SummaryOffset& g : groups) {
    const uint64_t g_end = g.group_start + g.group_length;
    auto it = record_at.find(g.group_start);
    bool ok = it != record_at.end() && g_end >= g.group_start && g_end <= footer_offset;
    for (; ok && it != record_at.end() && it->first < g_end; ++it) ok = it->second == g.group_opcode;
    ok = ok && (it == record_at.end() ? g_end == footer_offset : it->first == g_end);
    if (!ok) {
      return Status::error(ErrorCode::kMalformed, g.group_start,
                           std::string("SummaryOffset for ") + detail::opcode_name(g.group_opcode) + " (start " +
                               std::to_string(g.group_start) + ", length " + std::to_string(g.group_length) +
                               ") does not frame a run of such records in the summary");
    }
  }
  out.present = true;
  out.start = footer.summary_start;
  return {};
}

// Takes the summary's schemas, channels and statistics when they agree with the data-section
// walk and cover every message; otherwise says what is wrong (kMalformed) or missing
// (kIncomplete) and the caller scans the chunks' contents instead.
Status McapReader::merge_summary(const Summary& summary, const detail::DataWalk& walk) {
  const uint64_t at = summary.start;
  // Every ChunkIndex must describe a Chunk the walk found, exactly as its header does.
  std::map<uint64_t, const ChunkIndex*> by_offset;
  for (const auto& ci : walk.chunks) by_offset[ci.chunk_start_offset] = &ci;
  std::map<uint64_t, int> indexed;
  for (const auto& ci : summary.chunk_indexes) {
    auto it = by_offset.find(ci.chunk_start_offset);
    if (it == by_offset.end()) {
      return Status::error(ErrorCode::kMalformed, at,
                           "ChunkIndex points to offset " + std::to_string(ci.chunk_start_offset) +
                               " where the data section has no Chunk record");
    }
    const ChunkIndex& h = *it->second;
    if (++indexed[ci.chunk_start_offset] > 1 || ci.chunk_length != h.chunk_length ||
        ci.message_start_time != h.message_start_time || ci.message_end_time != h.message_end_time ||
        ci.compression != h.compression || ci.uncompressed_size != h.uncompressed_size ||
        (!ci.message_index_offsets.empty() && ci.message_index_offsets != h.message_index_offsets)) {
      return Status::error(ErrorCode::kMalformed, at,
                           "ChunkIndex for the Chunk at offset " + std::to_string(ci.chunk_start_offset) +
                               " disagrees with the Chunk record or its MessageIndex records (or is repeated)");
    }
  }
  if (!summary.have_stats) return Status::error(ErrorCode::kIncomplete, at, "summary has no Statistics record");
  const Statistics& st = summary.stats;
  if (st.chunk_count != walk.chunks.size()) {
    return Status::error(ErrorCode::kMalformed, at,
                         "Statistics chunk_count " + std::to_string(st.chunk_count) + " but the data section has " +
                             std::to_string(walk.chunks.size()) + " Chunk records");
  }
  if (st.message_count < walk.loose_messages || (walk.chunks.empty() && st.message_count != walk.loose_messages)) {
    return Status::error(ErrorCode::kMalformed, at,
                         "Statistics message_count " + std::to_string(st.message_count) + " but the data section has " +
                             std::to_string(walk.loose_messages) + " Message records outside " +
                             std::to_string(walk.chunks.size()) + " chunks");
  }
  if (st.message_count == 0 && !walk.chunks.empty()) {
    return Status::error(ErrorCode::kIncomplete, at,
                         "Statistics message_count is 0 but the data section has " +
                             std::to_string(walk.chunks.size()) + " Chunk records");
  }
  if (st.message_count > 0 && st.channel_message_counts.empty()) {
    return Status::error(ErrorCode::kIncomplete, at, "Statistics has no per-channel message counts");
  }
  uint64_t sum = 0;
  for (const auto& [id, n] : st.channel_message_counts) sum += n;
  if (!st.channel_message_counts.empty() && sum != st.message_count) {
    return Status::error(ErrorCode::kMalformed, at,
                         "Statistics per-channel counts add up to " + std::to_string(sum) + ", message_count is " +
                             std::to_string(st.message_count));
  }
  for (const auto& [id, n] : walk.loose_channel_counts) {
    auto it = st.channel_message_counts.find(id);
    if (it == st.channel_message_counts.end() || it->second < n) {
      return Status::error(ErrorCode::kMalformed, at,
                           "Statistics counts fewer messages on channel " + std::to_string(id) + " than the " +
                               std::to_string(n) + " outside chunks");
    }
  }
  if (st.message_count > 0) {
    for (const auto& ci : walk.chunks) {
      const bool empty = ci.message_start_time == 0 && ci.message_end_time == 0;
      if (!empty && (ci.message_start_time < st.message_start_time || ci.message_end_time > st.message_end_time)) {
        return Status::error(ErrorCode::kMalformed, at,
                             "the Chunk at offset " + std::to_string(ci.chunk_start_offset) +
                                 " has messages outside the Statistics time range");
      }
    }
    for (const auto& run : walk.loose) {
      if (run.start_time < st.message_start_time || run.end_time > st.message_end_time) {
        return Status::error(ErrorCode::kMalformed, run.offset,
                             "a Message outside chunks lies outside the Statistics time range");
      }
    }
  }
  // Schemas and channels: the summary's, and those outside chunks in the data section.
  std::map<uint16_t, Schema> schemas = summary.schemas;
  std::map<uint16_t, Channel> channels = summary.channels;
  for (const auto& [id, x] : walk.schemas) schemas.emplace(id, x);
  for (const auto& [id, x] : walk.channels) channels.emplace(id, x);
  auto need_channel = [&](uint16_t id) -> Status {
    if (channels.count(id) != 0) return {};
    return Status::error(ErrorCode::kIncomplete, at,
                         "summary has no Channel record for channel " + std::to_string(id) + ", which has messages");
  };
  for (const auto& [id, n] : st.channel_message_counts) {
    if (n == 0) continue;
    Status s = need_channel(id);
    if (!s.ok()) return s;
  }
  for (const auto& ci : walk.chunks) {
    for (const auto& [id, off] : ci.message_index_offsets) {
      Status s = need_channel(id);
      if (!s.ok()) return s;
    }
  }
  for (const auto& [id, ch] : channels) {
    if (ch.schema_id != 0 && schemas.count(ch.schema_id) == 0) {
      return Status::error(
          ErrorCode::kIncomplete, at,
          "summary has no Schema record for schema " + std::to_string(ch.schema_id) + " of channel " + ch.topic);
    }
  }
  schemas_ = std::move(schemas);
  channels_ = std::move(channels);
  stats_ = st;
  return {};
}

}  // namespace mpar::bag
