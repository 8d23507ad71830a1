#include "mpar/bag/reader.hpp"

#include <algorithm>
#include <set>

#include "chunk_io.hpp"
#include "reader_impl.hpp"

namespace mpar::bag {

using detail::Bytes;
using detail::Cursor;
using detail::kRecordPrefix;

// Message reads: through chunk + message indexes, or record by record for unchunked files.
namespace {

struct Pending {
  size_t chunk_slot = 0;
  detail::MessageRecord msg;
};

std::set<uint16_t> wanted_channels(const std::map<uint16_t, Channel>& channels,
                                   const std::vector<std::string>& topics) {
  std::set<uint16_t> ids;
  for (const auto& [id, ch] : channels) {
    if (topics.empty() || std::find(topics.begin(), topics.end(), ch.topic) != topics.end()) ids.insert(id);
  }
  return ids;
}

}  // namespace

Status McapReader::read_messages(const ReadFilter& filter, const MessageCallback& callback) {
  if (file_size_ == 0) return Status::error(ErrorCode::kNotOpen, 0, "read_messages: reader not open");
  if (filter.start_time_ns >= filter.end_time_ns) return {};
  if (unchunked_messages_) return read_linear(filter, callback);
  return read_indexed(filter, callback);
}

Status McapReader::read_indexed(const ReadFilter& filter, const MessageCallback& callback) {
  const std::set<uint16_t> wanted = wanted_channels(channels_, filter.topics);
  if (wanted.empty()) return {};
  std::vector<const ChunkIndex*> selected;
  for (const auto& ci : chunk_indexes_) {
    if (ci.message_end_time < filter.start_time_ns || ci.message_start_time >= filter.end_time_ns) continue;
    bool any = ci.message_index_offsets.empty();
    for (const auto& [id, off] : ci.message_index_offsets) any = any || wanted.count(id) > 0;
    if (any) selected.push_back(&ci);
  }
  std::stable_sort(selected.begin(), selected.end(), [](const ChunkIndex* a, const ChunkIndex* b) {
    return a->message_start_time != b->message_start_time ? a->message_start_time < b->message_start_time
                                                          : a->chunk_start_offset < b->chunk_start_offset;
  });

  auto& file = impl_->file;
  std::vector<detail::LoadedChunk> slots;
  std::vector<Pending> pending;
  Bytes idx;
  size_t i = 0;
  while (i < selected.size()) {
    // Chunks whose time ranges overlap are merged so the output stays in log-time order.
    size_t j = i + 1;
    uint64_t cluster_end = selected[i]->message_end_time;
    while (j < selected.size() && selected[j]->message_start_time < cluster_end) {
      cluster_end = std::max(cluster_end, selected[j]->message_end_time);
      ++j;
    }
    slots.resize(std::max(slots.size(), j - i));
    pending.clear();
    for (size_t k = i; k < j; ++k) {
      const ChunkIndex& ci = *selected[k];
      detail::LoadedChunk& lc = slots[k - i];
      detail::RecordPrefix p;
      Status s = detail::read_record_prefix(file, ci.chunk_start_offset, ci.chunk_start_offset + ci.chunk_length, p);
      if (!s.ok()) return s;
      if (p.end() != ci.chunk_start_offset + ci.chunk_length) {
        return Status::error(ErrorCode::kMalformed, p.offset,
                             "Chunk record length disagrees with its ChunkIndex chunk_length");
      }
      s = detail::load_chunk(file, p, options_.max_chunk_uncompressed_bytes, options_.verify_crcs, lc);
      if (!s.ok()) return s;
      auto take = [&](const detail::MessageRecord& m) -> Status {
        if (m.log_time < filter.start_time_ns || m.log_time >= filter.end_time_ns) return {};
        if (wanted.count(m.channel_id) == 0) {
          if (channels_.count(m.channel_id) == 0) {
            return Status::error(ErrorCode::kMalformed, p.offset,
                                 "Chunk holds a Message on unknown channel " + std::to_string(m.channel_id));
          }
          return {};
        }
        pending.push_back({k - i, m});
        return {};
      };
      if (ci.message_index_offsets.empty()) {
        s = detail::walk_chunk_records(lc.records, p.offset, [&](uint8_t op, Cursor& c, size_t) -> Status {
          if (op != static_cast<uint8_t>(Opcode::kMessage)) return {};
          const detail::MessageRecord m = detail::parse_message(c);
          if (!c.ok()) return c.status();
          return take(m);
        });
        if (!s.ok()) return s;
        continue;
      }
      const uint64_t idx_start = ci.chunk_start_offset + ci.chunk_length;
      s = file.read(idx_start, ci.message_index_length, idx, "MessageIndex records");
      if (!s.ok()) return s;
      for (const auto& [id, mio] : ci.message_index_offsets) {
        if (wanted.count(id) == 0) continue;
        const size_t at = static_cast<size_t>(mio - idx_start);
        if (idx.size() - at < kRecordPrefix || idx[at] != static_cast<uint8_t>(Opcode::kMessageIndex)) {
          return Status::error(ErrorCode::kMalformed, mio, "ChunkIndex message index offset does not point to a MessageIndex record");
        }
        const uint64_t len = detail::load_u64(idx.data() + at + 1);
        if (len > idx.size() - at - kRecordPrefix) {
          return Status::error(ErrorCode::kTruncated, mio, "MessageIndex record runs past message_index_length");
        }
        Cursor c(idx.data() + at + kRecordPrefix, static_cast<size_t>(len), mio + kRecordPrefix, "MessageIndex");
        uint16_t channel_id = 0;
        const auto entries = detail::parse_message_index(c, &channel_id);
        if (!c.ok()) return c.status();
        if (channel_id != id) {
          return Status::error(ErrorCode::kMalformed, mio, "MessageIndex channel id differs from its ChunkIndex key");
        }
        for (const auto& e : entries) {
          if (e.log_time < filter.start_time_ns || e.log_time >= filter.end_time_ns) continue;
          const auto& rec = lc.records;
          if (e.offset > rec.size() || rec.size() - e.offset < kRecordPrefix ||
              rec[e.offset] != static_cast<uint8_t>(Opcode::kMessage)) {
            return Status::error(ErrorCode::kMalformed, mio,
                                 "MessageIndex entry offset " + std::to_string(e.offset) +
                                     " does not point to a Message record in its chunk");
          }
          const uint64_t mlen = detail::load_u64(rec.data() + e.offset + 1);
          if (mlen > rec.size() - e.offset - kRecordPrefix) {
            return Status::error(ErrorCode::kTruncated, mio, "indexed Message record runs past its chunk");
          }
          Cursor mc(rec.data() + e.offset + kRecordPrefix, static_cast<size_t>(mlen), e.offset, "Message");
          const detail::MessageRecord m = detail::parse_message(mc);
          if (!mc.ok()) return mc.status();
          if (m.channel_id != id || m.log_time != e.log_time) {
            return Status::error(ErrorCode::kMalformed, mio,
                                 "MessageIndex entry disagrees with the Message it points to (channel/log_time)");
          }
          s = take(m);
          if (!s.ok()) return s;
        }
      }
    }
    std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
      return a.msg.log_time < b.msg.log_time;
    });
    for (const Pending& pm : pending) {
      MessageView v;
      v.channel = &channels_.at(pm.msg.channel_id);
      auto sit = schemas_.find(v.channel->schema_id);
      v.schema = sit == schemas_.end() ? nullptr : &sit->second;
      v.sequence = pm.msg.sequence;
      v.log_time_ns = pm.msg.log_time;
      v.publish_time_ns = pm.msg.publish_time;
      v.data = pm.msg.data;
      v.size = pm.msg.size;
      if (!callback(v)) return {};
    }
    i = j;
  }
  return {};
}

Status McapReader::read_linear(const ReadFilter& filter, const MessageCallback& callback) {
  const std::set<uint16_t> wanted = wanted_channels(channels_, filter.topics);
  auto& file = impl_->file;
  uint64_t pos = impl_->header_end;
  detail::LoadedChunk chunk;
  Bytes b;
  bool stop = false;
  auto emit = [&](const detail::MessageRecord& m) {
    if (m.log_time < filter.start_time_ns || m.log_time >= filter.end_time_ns) return;
    if (wanted.count(m.channel_id) == 0 || stop) return;
    MessageView v;
    v.channel = &channels_.at(m.channel_id);
    auto sit = schemas_.find(v.channel->schema_id);
    v.schema = sit == schemas_.end() ? nullptr : &sit->second;
    v.sequence = m.sequence;
    v.log_time_ns = m.log_time;
    v.publish_time_ns = m.publish_time;
    v.data = m.data;
    v.size = m.size;
    stop = !callback(v);
  };
  while (pos < data_end_ && !stop) {
    detail::RecordPrefix p;
    Status s = detail::read_record_prefix(file, pos, data_end_, p);
    if (!s.ok()) return s;
    if (p.opcode == static_cast<uint8_t>(Opcode::kMessage)) {
      s = file.read(p.offset + kRecordPrefix, p.length, b, "Message");
      if (!s.ok()) return s;
      Cursor c(b.data(), b.size(), p.offset + kRecordPrefix, "Message");
      emit(detail::parse_message(c));
      if (!c.ok()) return c.status();
    } else if (p.opcode == static_cast<uint8_t>(Opcode::kChunk)) {
      s = detail::load_chunk(file, p, options_.max_chunk_uncompressed_bytes, options_.verify_crcs, chunk);
      if (!s.ok()) return s;
      std::vector<detail::MessageRecord> msgs;
      s = detail::walk_chunk_records(chunk.records, p.offset, [&](uint8_t op, Cursor& c, size_t) -> Status {
        if (op == static_cast<uint8_t>(Opcode::kMessage)) msgs.push_back(detail::parse_message(c));
        return c.status();
      });
      if (!s.ok()) return s;
      std::stable_sort(msgs.begin(), msgs.end(), [](const auto& x, const auto& y) { return x.log_time < y.log_time; });
      for (const auto& m : msgs) emit(m);
    }
    pos = p.end();
  }
  return {};
}

}  // namespace mpar::bag
