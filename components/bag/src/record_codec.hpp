// SPDX-License-Identifier: Apache-2.0
#pragma once
// Serialisation of MCAP records to bytes and parsing of record bodies. Internal to mpar_bag.

#include <cstdint>
#include <string>
#include <vector>

#include "byte_io.hpp"
#include "mpar/bag/records.hpp"

namespace mpar::bag::detail {

/// opcode (1) + record length (8)
inline constexpr uint64_t kRecordPrefix = 9;
/// Footer body: summary_start, summary_offset_start, summary_crc.
inline constexpr uint64_t kFooterBody = 20;
inline constexpr uint64_t kFooterRecord = kRecordPrefix + kFooterBody;

void encode_header(Bytes& out, const Header& h);
void encode_footer(Bytes& out, const Footer& f);
void encode_schema(Bytes& out, const Schema& s);
void encode_channel(Bytes& out, const Channel& c);
void encode_message(Bytes& out, uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                    const uint8_t* data, size_t size);
/// Writes everything of a Chunk record except the compressed records themselves.
void encode_chunk_prefix(Bytes& out, uint64_t start, uint64_t end, uint64_t uncompressed_size, uint32_t crc,
                         const std::string& compression, uint64_t records_size);
void encode_message_index(Bytes& out, uint16_t channel_id, const std::vector<MessageIndexEntry>& entries);
void encode_chunk_index(Bytes& out, const ChunkIndex& ci);
void encode_statistics(Bytes& out, const Statistics& s);
void encode_summary_offset(Bytes& out, const SummaryOffset& so);
void encode_data_end(Bytes& out, uint32_t data_crc);
/// Metadata record: name, then the key/value map (writer side; used for rosbag2's "rosbag2" record).
void encode_metadata(Bytes& out, const std::string& name, const std::map<std::string, std::string>& metadata);
/// MetadataIndex record: offset and length (incl. opcode and length prefix) of a Metadata record.
void encode_metadata_index(Bytes& out, uint64_t offset, uint64_t length, const std::string& name);

// Parsers take a cursor over the record body (after opcode and length).
Header parse_header(Cursor& c);
Footer parse_footer(Cursor& c);
Schema parse_schema(Cursor& c);
Channel parse_channel(Cursor& c);
ChunkIndex parse_chunk_index(Cursor& c);
Statistics parse_statistics(Cursor& c);
SummaryOffset parse_summary_offset(Cursor& c);

struct ChunkHeader {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  uint64_t records_size = 0;
  const uint8_t* records = nullptr;
};
ChunkHeader parse_chunk(Cursor& c);

struct MessageRecord {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};
MessageRecord parse_message(Cursor& c);

std::vector<MessageIndexEntry> parse_message_index(Cursor& c, uint16_t* channel_id);

const char* opcode_name(uint8_t opcode);

}  // namespace mpar::bag::detail
