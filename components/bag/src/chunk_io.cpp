// SPDX-License-Identifier: Apache-2.0
#include "chunk_io.hpp"

#include "compression.hpp"
#include "mpar/bag/crc32.hpp"

namespace mpar::bag::detail {

bool opcode_allowed(uint8_t opcode) { return (opcode >= 0x01 && opcode <= 0x0F) || opcode >= 0x80; }

Status read_record_prefix(const FileReader& file, uint64_t offset, uint64_t end, RecordPrefix& out) {
  if (offset > end || end - offset < kRecordPrefix) {
    return Status::error(ErrorCode::kTruncated, offset,
                         "record prefix (opcode + length, 9 bytes) cut off: " +
                             std::to_string(end > offset ? end - offset : 0) + " bytes left");
  }
  std::vector<uint8_t> b;
  Status s = file.read(offset, kRecordPrefix, b, "record prefix");
  if (!s.ok()) return s;
  return decode_record_prefix(b.data(), offset, end, out);
}

Status decode_record_prefix(const uint8_t* b, uint64_t offset, uint64_t end, RecordPrefix& out) {
  out.offset = offset;
  out.opcode = b[0];
  out.length = load_u64(b + 1);
  if (!opcode_allowed(out.opcode)) {
    return Status::error(ErrorCode::kMalformed, offset,
                         "opcode " + std::to_string(out.opcode) + " is reserved: not an MCAP record (garbage data?)");
  }
  const uint64_t room = end - offset - kRecordPrefix;
  if (out.length > room) {
    return Status::error(ErrorCode::kTruncated, offset,
                         std::string(opcode_name(out.opcode)) + " record declares length " +
                             std::to_string(out.length) + " but only " + std::to_string(room) +
                             " bytes remain before offset " + std::to_string(end));
  }
  return {};
}

Status load_chunk(const FileReader& file, const RecordPrefix& prefix, uint64_t max_uncompressed, bool verify_crc,
                  LoadedChunk& out) {
  if (prefix.opcode != static_cast<uint8_t>(Opcode::kChunk)) {
    return Status::error(ErrorCode::kMalformed, prefix.offset,
                         std::string("expected a Chunk record, found ") + opcode_name(prefix.opcode));
  }
  Status s = file.read(prefix.offset + kRecordPrefix, prefix.length, out.raw, "Chunk record");
  if (!s.ok()) return s;
  Cursor c(out.raw.data(), out.raw.size(), prefix.offset + kRecordPrefix, "Chunk");
  out.header = parse_chunk(c);
  if (!c.ok()) return c.status();
  const ChunkHeader& h = out.header;
  if (h.uncompressed_size > max_uncompressed) {
    return Status::error(ErrorCode::kLimit, prefix.offset,
                         "Chunk uncompressed_size " + std::to_string(h.uncompressed_size) +
                             " exceeds the reader limit " + std::to_string(max_uncompressed));
  }
  if (h.message_start_time > h.message_end_time) {
    return Status::error(ErrorCode::kMalformed, prefix.offset, "Chunk message_start_time is after message_end_time");
  }
  s = decompress(h.compression, h.records, static_cast<size_t>(h.records_size), h.uncompressed_size, out.records,
                 prefix.offset);
  if (!s.ok()) return s;
  if (verify_crc && h.uncompressed_crc != 0) {
    const uint32_t crc = crc32(out.records.data(), out.records.size());
    if (crc != h.uncompressed_crc) {
      return Status::error(ErrorCode::kCrcMismatch, prefix.offset,
                           "Chunk uncompressed_crc is " + std::to_string(h.uncompressed_crc) +
                               " but the decompressed records give " + std::to_string(crc));
    }
  }
  return {};
}

Status walk_chunk_records(const std::vector<uint8_t>& records, uint64_t chunk_offset,
                          const std::function<Status(uint8_t, Cursor&, size_t)>& fn) {
  size_t pos = 0;
  const std::string where =
      "record in Chunk at file offset " + std::to_string(chunk_offset) + " (offset is within the decompressed records)";
  while (pos < records.size()) {
    if (records.size() - pos < kRecordPrefix) {
      return Status::error(ErrorCode::kTruncated, pos, where + ": record prefix cut off");
    }
    const uint8_t op = records[pos];
    const uint64_t len = load_u64(records.data() + pos + 1);
    if (len > records.size() - pos - kRecordPrefix) {
      return Status::error(ErrorCode::kTruncated, pos,
                           where + ": length " + std::to_string(len) + " runs past the chunk end");
    }
    if (!opcode_allowed(op)) {
      return Status::error(ErrorCode::kMalformed, pos, where + ": reserved opcode " + std::to_string(op));
    }
    Cursor c(records.data() + pos + kRecordPrefix, static_cast<size_t>(len), pos + kRecordPrefix, where.c_str());
    Status s = fn(op, c, pos);
    if (!s.ok()) return s;
    pos += static_cast<size_t>(kRecordPrefix + len);
  }
  return {};
}

}  // namespace mpar::bag::detail
