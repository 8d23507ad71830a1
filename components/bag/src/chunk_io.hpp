// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reading top-level records and chunk contents with every length checked. Internal to mpar_bag.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "file_reader.hpp"
#include "record_codec.hpp"

namespace mpar::bag::detail {

struct RecordPrefix {
  uint64_t offset = 0;  ///< file offset of the opcode byte
  uint8_t opcode = 0;
  uint64_t length = 0;  ///< body length
  uint64_t end() const { return offset + kRecordPrefix + length; }
};

/// Reads the opcode and length at `offset`; the record must end at or before `end`.
Status read_record_prefix(const FileReader& file, uint64_t offset, uint64_t end, RecordPrefix& out);
/// The same checks on 9 bytes already read (`end - offset >= 9` is the caller's).
Status decode_record_prefix(const uint8_t* bytes, uint64_t offset, uint64_t end, RecordPrefix& out);

/// True for opcodes the specification defines (0x01..0x0F) or leaves to users (>= 0x80).
bool opcode_allowed(uint8_t opcode);

struct LoadedChunk {
  ChunkHeader header;  ///< header.records points into `raw`
  std::vector<uint8_t> raw;
  std::vector<uint8_t> records;  ///< decompressed
};

/// Reads, decompresses and (if verify_crc) checks the Chunk record `prefix`.
Status load_chunk(const FileReader& file, const RecordPrefix& prefix, uint64_t max_uncompressed, bool verify_crc,
                  LoadedChunk& out);

/// Calls fn(opcode, body cursor, record position in chunk) for each record of decompressed chunk
/// data; `chunk_offset` is the file offset of the Chunk record, for error messages.
Status walk_chunk_records(const std::vector<uint8_t>& records, uint64_t chunk_offset,
                          const std::function<Status(uint8_t, Cursor&, size_t)>& fn);

}  // namespace mpar::bag::detail
