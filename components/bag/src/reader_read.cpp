// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <memory>
#include <queue>
#include <set>

#include "mpar/bag/crc32.hpp"
#include "mpar/bag/reader.hpp"
#include "reader_impl.hpp"

namespace mpar::bag {

using detail::Bytes;
using detail::Cursor;
using detail::kRecordPrefix;

// Message reads: a k-way merge by log time over "sources" (chunks, and runs of messages outside
// chunks), each loaded when the merge reaches its start time and released when it is used up,
// so that only sources overlapping in time are in memory together.
namespace {

struct Source {
  uint64_t start_time = 0;
  uint64_t end_time = 0;
  uint64_t offset = 0;  ///< file offset: orders equal log times as in the file
  const ChunkIndex* chunk = nullptr;
  const detail::LooseRun* run = nullptr;
};

// A source's wanted messages, in log-time order, pointing into its buffers.
struct Loaded {
  detail::LoadedChunk chunk;  ///< chunk sources: raw + decompressed records; runs: raw only
  std::vector<detail::MessageRecord> msgs;
  size_t next = 0;
  uint64_t offset = 0;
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
  const std::set<uint16_t> wanted = wanted_channels(channels_, filter.topics);
  if (wanted.empty()) return {};
  auto in_window = [&](uint64_t lo, uint64_t hi) { return hi >= filter.start_time_ns && lo < filter.end_time_ns; };

  std::vector<Source> sources;
  for (const auto& ci : chunk_indexes_) {
    if (!in_window(ci.message_start_time, ci.message_end_time)) continue;
    bool any = ci.message_index_offsets.empty();  // without message indexes: may hold any channel
    for (const auto& [id, off] : ci.message_index_offsets) any = any || wanted.count(id) > 0;
    if (any) sources.push_back({ci.message_start_time, ci.message_end_time, ci.chunk_start_offset, &ci, nullptr});
  }
  for (const auto& run : impl_->loose) {
    if (in_window(run.start_time, run.end_time))
      sources.push_back({run.start_time, run.end_time, run.offset, nullptr, &run});
  }
  std::sort(sources.begin(), sources.end(), [](const Source& a, const Source& b) {
    return a.start_time != b.start_time ? a.start_time < b.start_time : a.offset < b.offset;
  });

  auto& file = impl_->file;
  std::vector<std::unique_ptr<Loaded>> spare;  // buffers reused across sources
  auto load = [&](const Source& src, std::unique_ptr<Loaded>& out) -> Status {
    if (spare.empty()) {
      out = std::make_unique<Loaded>();
    } else {
      out = std::move(spare.back());
      spare.pop_back();
    }
    Loaded& l = *out;
    l.msgs.clear();
    l.next = 0;
    l.offset = src.offset;
    const Bytes* records = nullptr;
    uint64_t where = src.offset;
    if (src.chunk != nullptr) {
      const ChunkIndex& ci = *src.chunk;
      detail::RecordPrefix p;
      Status s = detail::read_record_prefix(file, ci.chunk_start_offset, ci.chunk_start_offset + ci.chunk_length, p);
      if (!s.ok()) return s;
      if (p.end() != ci.chunk_start_offset + ci.chunk_length) {
        return Status::error(ErrorCode::kMalformed, p.offset,
                             "Chunk record length disagrees with its ChunkIndex chunk_length");
      }
      s = detail::load_chunk(file, p, options_.max_chunk_uncompressed_bytes, options_.verify_crcs, l.chunk);
      if (!s.ok()) return s;
      records = &l.chunk.records;
    } else {
      Status s = file.read(src.run->offset, src.run->end - src.run->offset, l.chunk.raw, "Message records");
      if (!s.ok()) return s;
      records = &l.chunk.raw;
    }
    Status s = detail::walk_chunk_records(*records, where, [&](uint8_t op, Cursor& c, size_t) -> Status {
      if (op != static_cast<uint8_t>(Opcode::kMessage)) return {};
      const detail::MessageRecord m = detail::parse_message(c);
      if (!c.ok()) return c.status();
      // The merge relies on each source's declared time range.
      if (m.log_time < src.start_time || m.log_time > src.end_time) {
        return Status::error(ErrorCode::kMalformed, where,
                             std::string(src.chunk != nullptr ? "Chunk" : "Message run") + " declares messages in [" +
                                 std::to_string(src.start_time) + ", " + std::to_string(src.end_time) +
                                 "] but holds one at log time " + std::to_string(m.log_time));
      }
      if (wanted.count(m.channel_id) == 0) {
        if (channels_.count(m.channel_id) == 0) {
          return Status::error(
              ErrorCode::kMalformed, where,
              "a Message on channel " + std::to_string(m.channel_id) + ", which no Channel record defines");
        }
        return {};
      }
      if (m.log_time >= filter.start_time_ns && m.log_time < filter.end_time_ns) l.msgs.push_back(m);
      return {};
    });
    if (!s.ok()) return s;
    auto by_time = [](const detail::MessageRecord& a, const detail::MessageRecord& b) {
      return a.log_time < b.log_time;
    };
    if (!std::is_sorted(l.msgs.begin(), l.msgs.end(), by_time)) std::stable_sort(l.msgs.begin(), l.msgs.end(), by_time);
    return {};
  };

  // Min-heap on (log time of the next message, source offset).
  auto later = [](const std::unique_ptr<Loaded>& a, const std::unique_ptr<Loaded>& b) {
    const uint64_t ta = a->msgs[a->next].log_time, tb = b->msgs[b->next].log_time;
    return ta != tb ? ta > tb : a->offset > b->offset;
  };
  std::vector<std::unique_ptr<Loaded>> heap;
  size_t next_source = 0;
  uint64_t delivered = 0;
  bool stopped = false;
  while (!stopped) {
    // Load every source that may hold a message no later than the earliest one in hand.
    while (next_source < sources.size() &&
           (heap.empty() || sources[next_source].start_time <= heap.front()->msgs[heap.front()->next].log_time)) {
      std::unique_ptr<Loaded> l;
      Status s = load(sources[next_source++], l);
      if (!s.ok()) return s;
      if (l->msgs.empty()) {
        spare.push_back(std::move(l));
        continue;
      }
      heap.push_back(std::move(l));
      std::push_heap(heap.begin(), heap.end(), later);
    }
    if (heap.empty()) break;
    std::pop_heap(heap.begin(), heap.end(), later);
    Loaded& top = *heap.back();
    const detail::MessageRecord& m = top.msgs[top.next++];
    MessageView v;
    v.channel = &channels_.at(m.channel_id);
    auto sit = schemas_.find(v.channel->schema_id);
    v.schema = v.channel->schema_id == 0 || sit == schemas_.end() ? nullptr : &sit->second;
    v.sequence = m.sequence;
    v.log_time_ns = m.log_time;
    v.publish_time_ns = m.publish_time;
    v.data = m.data;
    v.size = m.size;
    ++delivered;
    stopped = !callback(v);
    if (top.next < top.msgs.size()) {
      std::push_heap(heap.begin(), heap.end(), later);
    } else {
      spare.push_back(std::move(heap.back()));
      heap.pop_back();
    }
  }
  // A whole-file read must deliver what the statistics promise (a summary can be wrong).
  const bool whole_file = filter.start_time_ns == 0 && filter.end_time_ns == UINT64_MAX && filter.topics.empty();
  if (whole_file && !stopped && stats_.message_end_time != UINT64_MAX && delivered != stats_.message_count) {
    return Status::error(ErrorCode::kMalformed, 0,
                         "read " + std::to_string(delivered) + " messages but the " +
                             (indexed_ ? "summary's Statistics record says " : "data section holds ") +
                             std::to_string(stats_.message_count));
  }
  return {};
}

Status McapReader::read_attachment(const AttachmentInfo& a, std::vector<uint8_t>& data) const {
  if (file_size_ == 0) return Status::error(ErrorCode::kNotOpen, 0, "read_attachment: reader not open");
  Bytes b;
  Status s = impl_->file.read(a.offset, a.length, b, "Attachment record");
  if (!s.ok()) return s;
  if (a.length < kRecordPrefix || b[0] != static_cast<uint8_t>(Opcode::kAttachment) ||
      detail::load_u64(b.data() + 1) != a.length - kRecordPrefix) {
    return Status::error(ErrorCode::kMalformed, a.offset, "no Attachment record of that length at this offset");
  }
  Cursor c(b.data() + kRecordPrefix, static_cast<size_t>(a.length - kRecordPrefix), a.offset + kRecordPrefix,
           "Attachment");
  uint64_t covered = 0;
  const AttachmentInfo head = detail::parse_attachment_head(c, &covered);
  const uint8_t* p = c.bytes(head.data_size, "attachment.data");
  const uint32_t stored = c.u32();
  if (!c.ok()) return c.status();
  if (options_.verify_crcs && stored != 0) {
    const uint32_t crc = crc32(b.data() + kRecordPrefix, static_cast<size_t>(covered));
    if (crc != stored) {
      return Status::error(ErrorCode::kCrcMismatch, a.offset,
                           "Attachment " + head.name + " crc is " + std::to_string(stored) + " but its fields give " +
                               std::to_string(crc));
    }
  }
  data.assign(p, p + head.data_size);
  return {};
}

}  // namespace mpar::bag
