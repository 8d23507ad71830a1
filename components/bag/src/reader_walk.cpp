// SPDX-License-Identifier: Apache-2.0
// One pass over the data section's top-level records: where the chunks, unchunked messages,
// attachments and metadata are, and the Schema/Channel records outside chunks. Only record
// prefixes and record heads are read (through a small window, so runs of small records cost one
// read each), never chunk bodies: cheap enough to do on every open, which is what lets the
// reader check an optional, possibly incomplete summary against what the file really holds.
#include <algorithm>

#include "reader_impl.hpp"

namespace mpar::bag::detail {
namespace {

// Window reads: 16 KiB covers a chunk's header and the MessageIndex records after it, and many
// small unchunked messages at once, while adding < 1 % of reads to a bag of 4 MiB chunks.
constexpr uint64_t kWindowBytes = 16 << 10;
// A chunk's head (times, sizes, CRC, compression name) is far shorter than this.
constexpr uint64_t kChunkHeadBytes = 4096;
// An attachment's head (times, name, media type, data length) is read up to this many bytes.
constexpr uint64_t kAttachmentHeadBytes = 64 << 10;

class Window {
 public:
  explicit Window(const FileReader& file) : file_(file) {}

  /// Points `p` at `n` bytes at `offset` (a larger `n` than the window is read as it is).
  Status get(uint64_t offset, uint64_t n, const uint8_t*& p, const char* what) {
    if (offset >= at_ && n <= buf_.size() && offset - at_ <= buf_.size() - n) {
      p = buf_.data() + (offset - at_);
      return {};
    }
    uint64_t want = std::max(n, kWindowBytes);
    if (offset <= file_.size()) want = std::max(n, std::min(want, file_.size() - offset));
    Status s = file_.read(offset, want, buf_, what);
    if (!s.ok()) {
      buf_.clear();
      return s;
    }
    at_ = offset;
    p = buf_.data();
    return {};
  }

 private:
  const FileReader& file_;
  uint64_t at_ = 0;
  Bytes buf_;
};

Status parse_chunk_head(const uint8_t* p, uint64_t n, const RecordPrefix& rp, uint64_t max_uncompressed,
                        ChunkIndex& ci) {
  Cursor c(p, static_cast<size_t>(n), rp.offset + kRecordPrefix, "Chunk");
  ci.message_start_time = c.u64();
  ci.message_end_time = c.u64();
  ci.uncompressed_size = c.u64();
  (void)c.u32();  // uncompressed_crc: checked when the chunk is loaded
  ci.compression = c.string("chunk.compression");
  ci.compressed_size = c.u64();
  if (!c.ok()) {
    if (n < rp.length) {
      return Status::error(
          ErrorCode::kMalformed, rp.offset,
          "Chunk head (times, sizes, compression name) is longer than " + std::to_string(kChunkHeadBytes) + " bytes");
    }
    return c.status();
  }
  const uint64_t room = rp.length - c.position();
  if (ci.compressed_size > room) {
    return Status::error(ErrorCode::kTruncated, c.offset(),
                         "Chunk: chunk.records needs " + std::to_string(ci.compressed_size) + " bytes but only " +
                             std::to_string(room) + " remain in the record");
  }
  if (ci.uncompressed_size > max_uncompressed) {
    return Status::error(ErrorCode::kLimit, rp.offset,
                         "Chunk uncompressed_size " + std::to_string(ci.uncompressed_size) +
                             " exceeds the reader limit " + std::to_string(max_uncompressed));
  }
  if (ci.message_start_time > ci.message_end_time) {
    return Status::error(ErrorCode::kMalformed, rp.offset, "Chunk message_start_time is after message_end_time");
  }
  ci.chunk_start_offset = rp.offset;
  ci.chunk_length = rp.end() - rp.offset;
  return {};
}

}  // namespace

AttachmentInfo parse_attachment_head(Cursor& c, uint64_t* crc_covered_bytes) {
  AttachmentInfo a;
  a.log_time_ns = c.u64();
  a.create_time_ns = c.u64();
  a.name = c.string("attachment.name");
  a.media_type = c.string("attachment.media_type");
  a.data_size = c.u64();
  *crc_covered_bytes = c.position() + a.data_size;
  return a;
}

MetadataInfo parse_metadata(Cursor& c) {
  MetadataInfo m;
  m.name = c.string("metadata.name");
  m.metadata = c.string_map("metadata.metadata");
  return m;
}

Status walk_data_section(const FileReader& file, uint64_t begin, uint64_t end, bool stop_at_data_end,
                         uint64_t max_chunk_uncompressed, DataWalk& out) {
  Window w(file);
  uint64_t pos = begin;
  bool ended = false;
  constexpr size_t kNone = SIZE_MAX;
  size_t index_owner = kNone;  // the chunk whose MessageIndex records may follow
  const uint8_t* p = nullptr;
  while (pos < end && !ended) {
    if (end - pos < kRecordPrefix) {
      return Status::error(
          ErrorCode::kTruncated, pos,
          "record prefix (opcode + length, 9 bytes) cut off: " + std::to_string(end - pos) + " bytes left");
    }
    Status s = w.get(pos, kRecordPrefix, p, "record prefix");
    if (!s.ok()) return s;
    RecordPrefix rp;
    s = decode_record_prefix(p, pos, end, rp);
    if (!s.ok()) return s;
    const uint64_t body = pos + kRecordPrefix;
    const char* name = opcode_name(rp.opcode);
    size_t next_owner = kNone;
    switch (static_cast<Opcode>(rp.opcode)) {
      case Opcode::kHeader:
        return Status::error(ErrorCode::kMalformed, pos, "a second Header record in the data section");
      case Opcode::kDataEnd:
      case Opcode::kFooter:
        out.data_end = pos;
        ended = true;
        continue;
      case Opcode::kChunk: {
        const uint64_t n = std::min(rp.length, kChunkHeadBytes);
        s = w.get(body, n, p, "Chunk head");
        if (!s.ok()) return s;
        ChunkIndex ci;
        s = parse_chunk_head(p, n, rp, max_chunk_uncompressed, ci);
        if (!s.ok()) return s;
        out.chunks.push_back(std::move(ci));
        next_owner = out.chunks.size() - 1;
        break;
      }
      case Opcode::kMessageIndex: {
        if (index_owner == kNone) break;  // not after a chunk: nothing to index
        if (rp.length < 2) {
          return Status::error(ErrorCode::kTruncated, pos, "MessageIndex record too short for its channel id");
        }
        s = w.get(body, 2, p, "MessageIndex channel id");
        if (!s.ok()) return s;
        ChunkIndex& ci = out.chunks[index_owner];
        ci.message_index_offsets[static_cast<uint16_t>(p[0] | (p[1] << 8))] = pos;
        ci.message_index_length = rp.end() - (ci.chunk_start_offset + ci.chunk_length);
        next_owner = index_owner;
        break;
      }
      case Opcode::kMessage: {
        constexpr uint64_t kHead = 2 + 4 + 8 + 8;
        if (rp.length < kHead) {
          return Status::error(ErrorCode::kTruncated, pos,
                               "Message record of " + std::to_string(rp.length) +
                                   " bytes is shorter than its 22-byte head (channel, sequence, times)");
        }
        s = w.get(body, kHead, p, "Message head");
        if (!s.ok()) return s;
        Cursor c(p, kHead, body, "Message");
        const uint16_t channel = c.u16();
        (void)c.u32();
        const uint64_t t = c.u64();
        if (!out.loose.empty() && out.loose.back().end == pos && pos - out.loose.back().offset < kLooseRunBytes) {
          LooseRun& run = out.loose.back();
          run.end = rp.end();
          run.start_time = std::min(run.start_time, t);
          run.end_time = std::max(run.end_time, t);
        } else {
          out.loose.push_back({pos, rp.end(), t, t});
        }
        ++out.loose_messages;
        ++out.loose_channel_counts[channel];
        break;
      }
      case Opcode::kSchema:
      case Opcode::kChannel:
      case Opcode::kMetadata: {
        s = w.get(body, rp.length, p, name);
        if (!s.ok()) return s;
        Cursor c(p, static_cast<size_t>(rp.length), body, name);
        if (rp.opcode == static_cast<uint8_t>(Opcode::kSchema)) {
          Schema x = parse_schema(c);
          // Schema id 0 is reserved (channels without a schema): such a record is ignored.
          if (c.ok() && x.id != 0) out.schemas.emplace(x.id, std::move(x));
        } else if (rp.opcode == static_cast<uint8_t>(Opcode::kChannel)) {
          Channel x = parse_channel(c);
          if (c.ok()) out.channels.emplace(x.id, std::move(x));
        } else {
          MetadataInfo m = parse_metadata(c);
          m.offset = pos;
          if (c.ok()) out.metadata.push_back(std::move(m));
        }
        if (!c.ok()) return c.status();
        break;
      }
      case Opcode::kAttachment: {
        const uint64_t n = std::min(rp.length, kAttachmentHeadBytes);
        s = w.get(body, n, p, "Attachment head");
        if (!s.ok()) return s;
        Cursor c(p, static_cast<size_t>(n), body, "Attachment");
        uint64_t covered = 0;
        AttachmentInfo a = parse_attachment_head(c, &covered);
        if (!c.ok()) return c.status();
        if (a.data_size > rp.length || covered + 4 > rp.length) {
          return Status::error(ErrorCode::kTruncated, pos,
                               "Attachment data of " + std::to_string(a.data_size) +
                                   " bytes and its CRC run past the " + std::to_string(rp.length) + "-byte record");
        }
        a.offset = pos;
        a.length = rp.end() - pos;
        out.attachments.push_back(std::move(a));
        break;
      }
      default: break;  // summary records, user records (opcode >= 0x80): not data
    }
    index_owner = next_owner;
    pos = rp.end();
  }
  if (!ended) {
    if (stop_at_data_end) {
      return Status::error(ErrorCode::kTruncated, pos,
                           "the data section ends without a DataEnd or Footer record: the file is "
                           "truncated (writer died?); run recover");
    }
    out.data_end = end;
  }
  return {};
}

}  // namespace mpar::bag::detail
