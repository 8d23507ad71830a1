// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <set>

#include "mpar/bag/reader.hpp"
#include "reader_impl.hpp"

namespace mpar::bag {

using detail::Cursor;

// Rebuilds schemas, channels and statistics from the data section when the summary is missing,
// damaged, inconsistent or incomplete: every chunk is decompressed and its records counted.
Status McapReader::scan_chunk_contents(const detail::DataWalk& walk, const Summary* summary) {
  auto& file = impl_->file;
  schemas_ = walk.schemas;
  channels_ = walk.channels;
  if (summary != nullptr) {
    for (const auto& [id, x] : summary->schemas) schemas_.emplace(id, x);
    for (const auto& [id, x] : summary->channels) channels_.emplace(id, x);
  }
  stats_ = {};
  std::map<uint16_t, uint64_t> counts = walk.loose_channel_counts;
  bool any = false;
  auto add_time = [&](uint64_t lo, uint64_t hi) {
    stats_.message_start_time = any ? std::min(stats_.message_start_time, lo) : lo;
    stats_.message_end_time = any ? std::max(stats_.message_end_time, hi) : hi;
    any = true;
  };
  for (const auto& run : walk.loose) add_time(run.start_time, run.end_time);

  detail::LoadedChunk chunk;
  for (ChunkIndex& ci : chunk_indexes_) {
    detail::RecordPrefix p;
    Status s = detail::read_record_prefix(file, ci.chunk_start_offset, ci.chunk_start_offset + ci.chunk_length, p);
    if (!s.ok()) return s;
    s = detail::load_chunk(file, p, options_.max_chunk_uncompressed_bytes, options_.verify_crcs, chunk);
    if (!s.ok()) return s;
    std::set<uint16_t> seen;
    s = detail::walk_chunk_records(chunk.records, p.offset, [&](uint8_t op, Cursor& c, size_t) -> Status {
      switch (static_cast<Opcode>(op)) {
        case Opcode::kSchema: {
          Schema x = detail::parse_schema(c);
          if (c.ok() && x.id != 0) schemas_.emplace(x.id, std::move(x));
          break;
        }
        case Opcode::kChannel: {
          Channel x = detail::parse_channel(c);
          if (c.ok()) channels_.emplace(x.id, std::move(x));
          break;
        }
        case Opcode::kMessage: {
          const detail::MessageRecord m = detail::parse_message(c);
          if (!c.ok()) break;
          if (m.log_time < ci.message_start_time || m.log_time > ci.message_end_time) {
            return Status::error(ErrorCode::kMalformed, p.offset,
                                 "Chunk declares messages in [" + std::to_string(ci.message_start_time) + ", " +
                                     std::to_string(ci.message_end_time) + "] but holds one at log time " +
                                     std::to_string(m.log_time));
          }
          ++counts[m.channel_id];
          ++stats_.message_count;
          add_time(m.log_time, m.log_time);
          seen.insert(m.channel_id);
          break;
        }
        default:
          return Status::error(ErrorCode::kMalformed, p.offset,
                               std::string("a Chunk may hold only Schema, Channel and Message records, found ") +
                                   detail::opcode_name(op));
      }
      return c.status();
    });
    if (!s.ok()) return s;
    // MessageIndex records that leave out a channel of the chunk cannot select it by topic.
    for (uint16_t id : seen) {
      if (!ci.message_index_offsets.empty() && ci.message_index_offsets.count(id) == 0) {
        ci.message_index_offsets.clear();
        ci.message_index_length = 0;
        break;
      }
    }
  }
  stats_.message_count += walk.loose_messages;
  for (const auto& [id, n] : counts) {
    if (channels_.count(id) == 0) {
      return Status::error(ErrorCode::kMalformed, impl_->header_end,
                           std::to_string(n) + " Message records on channel " + std::to_string(id) +
                               ", which no Channel record in the file defines");
    }
  }
  for (const auto& [id, ch] : channels_) {
    if (ch.schema_id != 0 && schemas_.count(ch.schema_id) == 0) {
      return Status::error(ErrorCode::kMalformed, impl_->header_end,
                           "channel " + ch.topic + " refers to schema " + std::to_string(ch.schema_id) +
                               ", which no Schema record in the file defines");
    }
  }
  stats_.channel_message_counts = std::move(counts);
  stats_.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  stats_.attachment_count = static_cast<uint32_t>(attachments_.size());
  stats_.metadata_count = static_cast<uint32_t>(metadata_.size());
  return {};
}

}  // namespace mpar::bag
