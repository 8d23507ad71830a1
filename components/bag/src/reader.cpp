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
  unchunked_messages_ = false;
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
    return Status::error(ErrorCode::kBadMagic, 0, "file is " + std::to_string(file_size_) +
                                                      " bytes, shorter than the 8-byte MCAP magic");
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
    return Status::error(ErrorCode::kMalformed, p.offset,
                         std::string("the first record after the magic must be a Header, found ") +
                             detail::opcode_name(p.opcode));
  }
  s = file.read(p.offset + kRecordPrefix, p.length, b, "Header record");
  if (!s.ok()) return s;
  {
    Cursor c(b.data(), b.size(), p.offset + kRecordPrefix, "Header");
    header_ = detail::parse_header(c);
    if (!c.ok()) return c.status();
  }
  impl_->header_end = p.end();

  if (!options_.use_summary) {
    summary_status_ = Status::error(ErrorCode::kInvalidArgument, 0, "summary disabled by ReaderOptions");
  } else {
    const uint64_t tail = detail::kFooterRecord + kMagic.size();
    if (file_size_ < impl_->header_end + tail) {
      summary_status_ = Status::error(ErrorCode::kTruncated, file_size_, "file too short for Footer + magic");
    } else {
      summary_status_ = load_summary(file_size_ - tail);
    }
  }
  if (summary_status_.ok()) {
    indexed_ = true;
    return {};
  }
  schemas_.clear();
  channels_.clear();
  stats_ = {};
  chunk_indexes_.clear();
  return linear_scan();
}

Status McapReader::load_summary(uint64_t footer_offset) {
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
    return Status::error(ErrorCode::kMalformed, footer_offset, "Footer says the file has no summary section");
  }
  if (footer.summary_start < impl_->header_end || footer.summary_start > footer_offset) {
    return Status::error(ErrorCode::kMalformed, footer_offset,
                         "Footer summary_start " + std::to_string(footer.summary_start) +
                             " is outside [end of Header, Footer]");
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
  bool have_stats = false;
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
                           std::string("summary ") + detail::opcode_name(op) + " record length " +
                               std::to_string(len) + " runs past the Footer");
    }
    if (!detail::opcode_allowed(op)) {
      return Status::error(ErrorCode::kMalformed, off, "reserved opcode " + std::to_string(op) + " in summary");
    }
    Cursor c(sum.data() + pos + kRecordPrefix, static_cast<size_t>(len), off + kRecordPrefix,
             detail::opcode_name(op));
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        Schema x = detail::parse_schema(c);
        if (c.ok()) schemas_[x.id] = std::move(x);
        break;
      }
      case Opcode::kChannel: {
        Channel x = detail::parse_channel(c);
        if (c.ok()) channels_[x.id] = std::move(x);
        break;
      }
      case Opcode::kStatistics:
        stats_ = detail::parse_statistics(c);
        have_stats = true;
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
        for (const auto& [id, mio] : ci.message_index_offsets) {
          if (mio < chunk_end || mio >= chunk_end + ci.message_index_length) {
            return Status::error(ErrorCode::kMalformed, off,
                                 "ChunkIndex message index offset for channel " + std::to_string(id) +
                                     " lies outside the chunk's message index records");
          }
        }
        chunk_indexes_.push_back(std::move(ci));
        break;
      }
      default:
        break;  // SummaryOffset and records this reader does not use
    }
    if (!c.ok()) return c.status();
    pos += static_cast<size_t>(kRecordPrefix + len);
  }
  if (!have_stats) {
    return Status::error(ErrorCode::kMalformed, footer.summary_start, "summary has no Statistics record");
  }
  if (stats_.message_count > 0 && stats_.chunk_count != chunk_indexes_.size()) {
    return Status::error(ErrorCode::kMalformed, footer.summary_start,
                         "Statistics chunk_count " + std::to_string(stats_.chunk_count) + " but " +
                             std::to_string(chunk_indexes_.size()) +
                             " ChunkIndex records (unchunked or partly indexed file)");
  }
  for (const auto& [id, ch] : channels_) {
    if (ch.schema_id != 0 && schemas_.count(ch.schema_id) == 0) {
      return Status::error(ErrorCode::kMalformed, footer.summary_start,
                           "channel " + ch.topic + " refers to schema " + std::to_string(ch.schema_id) +
                               " that the summary does not contain");
    }
  }
  data_end_ = footer.summary_start;
  return {};
}

}  // namespace mpar::bag
