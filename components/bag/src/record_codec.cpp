// SPDX-License-Identifier: Apache-2.0
#include "record_codec.hpp"

namespace mpar::bag::detail {
namespace {

// Reserves the record prefix, lets `body` append, then patches the length.
template <class F>
void record(Bytes& out, Opcode op, F&& body) {
  put_u8(out, static_cast<uint8_t>(op));
  const size_t len_at = out.size();
  put_u64(out, 0);
  body();
  store_u64(out.data() + len_at, out.size() - len_at - 8);
}

}  // namespace

void encode_header(Bytes& out, const Header& h) {
  record(out, Opcode::kHeader, [&] {
    put_string(out, h.profile);
    put_string(out, h.library);
  });
}

void encode_footer(Bytes& out, const Footer& f) {
  record(out, Opcode::kFooter, [&] {
    put_u64(out, f.summary_start);
    put_u64(out, f.summary_offset_start);
    put_u32(out, f.summary_crc);
  });
}

void encode_schema(Bytes& out, const Schema& s) {
  record(out, Opcode::kSchema, [&] {
    put_u16(out, s.id);
    put_string(out, s.name);
    put_string(out, s.encoding);
    put_string(out, s.data);
  });
}

void encode_channel(Bytes& out, const Channel& c) {
  record(out, Opcode::kChannel, [&] {
    put_u16(out, c.id);
    put_u16(out, c.schema_id);
    put_string(out, c.topic);
    put_string(out, c.message_encoding);
    put_string_map(out, c.metadata);
  });
}

void encode_message(Bytes& out, uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                    const uint8_t* data, size_t size) {
  put_u8(out, static_cast<uint8_t>(Opcode::kMessage));
  put_u64(out, 2 + 4 + 8 + 8 + size);
  put_u16(out, channel_id);
  put_u32(out, sequence);
  put_u64(out, log_time);
  put_u64(out, publish_time);
  put_raw(out, data, size);
}

void encode_chunk_prefix(Bytes& out, uint64_t start, uint64_t end, uint64_t uncompressed_size, uint32_t crc,
                         const std::string& compression, uint64_t records_size) {
  put_u8(out, static_cast<uint8_t>(Opcode::kChunk));
  put_u64(out, 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + records_size);
  put_u64(out, start);
  put_u64(out, end);
  put_u64(out, uncompressed_size);
  put_u32(out, crc);
  put_string(out, compression);
  put_u64(out, records_size);
}

void encode_message_index(Bytes& out, uint16_t channel_id, const std::vector<MessageIndexEntry>& entries) {
  record(out, Opcode::kMessageIndex, [&] {
    put_u16(out, channel_id);
    put_u32(out, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& e : entries) {
      put_u64(out, e.log_time);
      put_u64(out, e.offset);
    }
  });
}

void encode_chunk_index(Bytes& out, const ChunkIndex& ci) {
  record(out, Opcode::kChunkIndex, [&] {
    put_u64(out, ci.message_start_time);
    put_u64(out, ci.message_end_time);
    put_u64(out, ci.chunk_start_offset);
    put_u64(out, ci.chunk_length);
    put_u32(out, static_cast<uint32_t>(ci.message_index_offsets.size() * 10));
    for (const auto& [id, off] : ci.message_index_offsets) {
      put_u16(out, id);
      put_u64(out, off);
    }
    put_u64(out, ci.message_index_length);
    put_string(out, ci.compression);
    put_u64(out, ci.compressed_size);
    put_u64(out, ci.uncompressed_size);
  });
}

void encode_statistics(Bytes& out, const Statistics& s) {
  record(out, Opcode::kStatistics, [&] {
    put_u64(out, s.message_count);
    put_u16(out, s.schema_count);
    put_u32(out, s.channel_count);
    put_u32(out, s.attachment_count);
    put_u32(out, s.metadata_count);
    put_u32(out, s.chunk_count);
    put_u64(out, s.message_start_time);
    put_u64(out, s.message_end_time);
    put_u32(out, static_cast<uint32_t>(s.channel_message_counts.size() * 10));
    for (const auto& [id, n] : s.channel_message_counts) {
      put_u16(out, id);
      put_u64(out, n);
    }
  });
}

void encode_summary_offset(Bytes& out, const SummaryOffset& so) {
  record(out, Opcode::kSummaryOffset, [&] {
    put_u8(out, so.group_opcode);
    put_u64(out, so.group_start);
    put_u64(out, so.group_length);
  });
}

void encode_data_end(Bytes& out, uint32_t data_crc) {
  record(out, Opcode::kDataEnd, [&] { put_u32(out, data_crc); });
}

void encode_metadata(Bytes& out, const std::string& name, const std::map<std::string, std::string>& metadata) {
  record(out, Opcode::kMetadata, [&] {
    put_string(out, name);
    put_string_map(out, metadata);
  });
}

void encode_metadata_index(Bytes& out, uint64_t offset, uint64_t length, const std::string& name) {
  record(out, Opcode::kMetadataIndex, [&] {
    put_u64(out, offset);
    put_u64(out, length);
    put_string(out, name);
  });
}

Header parse_header(Cursor& c) {
  Header h;
  h.profile = c.string("header.profile");
  h.library = c.string("header.library");
  return h;
}

Footer parse_footer(Cursor& c) {
  Footer f;
  f.summary_start = c.u64();
  f.summary_offset_start = c.u64();
  f.summary_crc = c.u32();
  return f;
}

Schema parse_schema(Cursor& c) {
  Schema s;
  s.id = c.u16();
  s.name = c.string("schema.name");
  s.encoding = c.string("schema.encoding");
  s.data = c.string("schema.data");
  return s;
}

Channel parse_channel(Cursor& c) {
  Channel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.string("channel.topic");
  ch.message_encoding = c.string("channel.message_encoding");
  ch.metadata = c.string_map("channel.metadata");
  return ch;
}

ChunkIndex parse_chunk_index(Cursor& c) {
  ChunkIndex ci;
  ci.message_start_time = c.u64();
  ci.message_end_time = c.u64();
  ci.chunk_start_offset = c.u64();
  ci.chunk_length = c.u64();
  ci.message_index_offsets = c.u16_u64_map("chunk_index.message_index_offsets");
  ci.message_index_length = c.u64();
  ci.compression = c.string("chunk_index.compression");
  ci.compressed_size = c.u64();
  ci.uncompressed_size = c.u64();
  return ci;
}

Statistics parse_statistics(Cursor& c) {
  Statistics s;
  s.message_count = c.u64();
  s.schema_count = c.u16();
  s.channel_count = c.u32();
  s.attachment_count = c.u32();
  s.metadata_count = c.u32();
  s.chunk_count = c.u32();
  s.message_start_time = c.u64();
  s.message_end_time = c.u64();
  s.channel_message_counts = c.u16_u64_map("statistics.channel_message_counts");
  return s;
}

SummaryOffset parse_summary_offset(Cursor& c) {
  SummaryOffset so;
  so.group_opcode = c.u8();
  so.group_start = c.u64();
  so.group_length = c.u64();
  return so;
}

ChunkHeader parse_chunk(Cursor& c) {
  ChunkHeader h;
  h.message_start_time = c.u64();
  h.message_end_time = c.u64();
  h.uncompressed_size = c.u64();
  h.uncompressed_crc = c.u32();
  h.compression = c.string("chunk.compression");
  h.records_size = c.u64();
  h.records = c.bytes(h.records_size, "chunk.records");
  return h;
}

MessageRecord parse_message(Cursor& c) {
  MessageRecord m;
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time = c.u64();
  m.publish_time = c.u64();
  m.size = c.remaining();
  m.data = c.bytes(m.size, "message.data");
  return m;
}

std::vector<MessageIndexEntry> parse_message_index(Cursor& c, uint16_t* channel_id) {
  std::vector<MessageIndexEntry> entries;
  *channel_id = c.u16();
  const uint32_t n = c.u32();
  if (!c.ok()) return entries;
  if (n % 16 != 0) {
    c.fail(ErrorCode::kMalformed,
           "message_index.records byte length " + std::to_string(n) + " is not a multiple of 16");
    return entries;
  }
  if (n > c.remaining()) {
    c.fail(ErrorCode::kTruncated, "message_index.records length " + std::to_string(n) + " exceeds the record");
    return entries;
  }
  entries.resize(n / 16);
  for (auto& e : entries) {
    e.log_time = c.u64();
    e.offset = c.u64();
  }
  return entries;
}

const char* opcode_name(uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kHeader: return "Header";
    case Opcode::kFooter: return "Footer";
    case Opcode::kSchema: return "Schema";
    case Opcode::kChannel: return "Channel";
    case Opcode::kMessage: return "Message";
    case Opcode::kChunk: return "Chunk";
    case Opcode::kMessageIndex: return "MessageIndex";
    case Opcode::kChunkIndex: return "ChunkIndex";
    case Opcode::kAttachment: return "Attachment";
    case Opcode::kAttachmentIndex: return "AttachmentIndex";
    case Opcode::kStatistics: return "Statistics";
    case Opcode::kMetadata: return "Metadata";
    case Opcode::kMetadataIndex: return "MetadataIndex";
    case Opcode::kSummaryOffset: return "SummaryOffset";
    case Opcode::kDataEnd: return "DataEnd";
  }
  return "unknown";
}

}  // namespace mpar::bag::detail
