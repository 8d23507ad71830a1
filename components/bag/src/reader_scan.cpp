#include "mpar/bag/reader.hpp"

#include <algorithm>

#include "chunk_io.hpp"
#include "reader_impl.hpp"

namespace mpar::bag {

using detail::Bytes;
using detail::Cursor;
using detail::kRecordPrefix;

// Linear scan of the data section, used when the summary is missing or corrupt.
Status McapReader::linear_scan() {
  auto& file = impl_->file;
  uint64_t pos = impl_->header_end;
  bool ended = false;
  bool first_message = true;
  detail::LoadedChunk chunk;
  Bytes b;
  auto count_message = [&](uint16_t channel_id, uint64_t t) -> Status {
    if (channels_.count(channel_id) == 0) {
      return Status::error(ErrorCode::kMalformed, pos,
                           "Message on channel " + std::to_string(channel_id) + " before its Channel record");
    }
    ++stats_.message_count;
    ++stats_.channel_message_counts[channel_id];
    if (first_message) {
      stats_.message_start_time = stats_.message_end_time = t;
      first_message = false;
    } else {
      stats_.message_start_time = std::min(stats_.message_start_time, t);
      stats_.message_end_time = std::max(stats_.message_end_time, t);
    }
    return {};
  };
  auto handle = [&](uint8_t op, Cursor& c) -> Status {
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
      case Opcode::kMessage: {
        const detail::MessageRecord m = detail::parse_message(c);
        if (c.ok()) return count_message(m.channel_id, m.log_time);
        break;
      }
      default:
        break;
    }
    return c.status();
  };

  while (pos < file_size_ && !ended) {
    detail::RecordPrefix p;
    Status s = detail::read_record_prefix(file, pos, file_size_, p);
    if (!s.ok()) return s;
    switch (static_cast<Opcode>(p.opcode)) {
      case Opcode::kHeader:
        return Status::error(ErrorCode::kMalformed, pos, "a second Header record in the data section");
      case Opcode::kDataEnd:
      case Opcode::kFooter:
        data_end_ = pos;
        ended = true;
        continue;
      case Opcode::kChunk: {
        s = detail::load_chunk(file, p, options_.max_chunk_uncompressed_bytes, options_.verify_crcs, chunk);
        if (!s.ok()) return s;
        ChunkIndex ci;
        ci.message_start_time = chunk.header.message_start_time;
        ci.message_end_time = chunk.header.message_end_time;
        ci.chunk_start_offset = p.offset;
        ci.chunk_length = p.end() - p.offset;
        ci.compression = chunk.header.compression;
        ci.compressed_size = chunk.header.records_size;
        ci.uncompressed_size = chunk.header.uncompressed_size;
        s = detail::walk_chunk_records(chunk.records, p.offset, [&](uint8_t op, Cursor& c, size_t) {
          if (op != static_cast<uint8_t>(Opcode::kSchema) && op != static_cast<uint8_t>(Opcode::kChannel) &&
              op != static_cast<uint8_t>(Opcode::kMessage)) {
            return Status::error(ErrorCode::kMalformed, p.offset,
                                 std::string("a Chunk may hold only Schema, Channel and Message records, found ") +
                                     detail::opcode_name(op));
          }
          return handle(op, c);
        });
        if (!s.ok()) return s;
        chunk_indexes_.push_back(std::move(ci));
        ++stats_.chunk_count;
        break;
      }
      case Opcode::kSchema:
      case Opcode::kChannel:
      case Opcode::kMessage: {
        s = file.read(p.offset + kRecordPrefix, p.length, b, detail::opcode_name(p.opcode));
        if (!s.ok()) return s;
        Cursor c(b.data(), b.size(), p.offset + kRecordPrefix, detail::opcode_name(p.opcode));
        if (p.opcode == static_cast<uint8_t>(Opcode::kMessage)) unchunked_messages_ = true;
        s = handle(p.opcode, c);
        if (!s.ok()) return s;
        break;
      }
      default:
        break;  // indexes, attachments, metadata, user records: not needed for reading
    }
    pos = p.end();
  }
  if (!ended) {
    return Status::error(ErrorCode::kTruncated, pos,
                         "the data section ends without a DataEnd or Footer record: the file is "
                         "truncated (writer died?); run recover (summary: " + summary_status_.to_string() + ")");
  }
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  return {};
}

}  // namespace mpar::bag
