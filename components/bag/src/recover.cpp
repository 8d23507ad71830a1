// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/recover.hpp"

#include <map>

#include "chunk_io.hpp"
#include "mpar/bag/rosbag2_metadata.hpp"

namespace mpar::bag {

using detail::Cursor;
using detail::kRecordPrefix;

namespace {

// Copies schemas/channels/messages into the new file, renumbering ids as the writer assigns them.
class Rewriter {
 public:
  explicit Rewriter(McapWriter& w) : w_(w) {}

  Status schema(const Schema& s, RecoverReport& r) {
    if (schema_map_.count(s.id) != 0u) return {};
    auto id = w_.add_schema(s.name, s.encoding, s.data);
    if (!id.ok()) return id.status;
    schema_map_[s.id] = id.value;
    ++r.schemas_kept;
    return {};
  }
  Status channel(const Channel& c, RecoverReport& r) {
    if (channel_map_.count(c.id) != 0u) return {};
    uint16_t schema_id = 0;
    if (c.schema_id != 0) {
      auto it = schema_map_.find(c.schema_id);
      if (it == schema_map_.end()) return {};  // its schema was lost: drop the channel
      schema_id = it->second;
    }
    auto id = w_.add_channel(c.topic, schema_id, c.message_encoding, c.metadata);
    if (!id.ok()) return id.status;
    channel_map_[c.id] = id.value;
    ++r.channels_kept;
    return {};
  }
  /// Returns false in *kept when the message's channel is unknown.
  Status message(const detail::MessageRecord& m, bool* kept) {
    auto it = channel_map_.find(m.channel_id);
    *kept = it != channel_map_.end();
    if (!*kept) return {};
    return w_.write(it->second, m.sequence, m.log_time, m.publish_time, m.data, m.size);
  }

 private:
  McapWriter& w_;
  std::map<uint16_t, uint16_t> schema_map_;
  std::map<uint16_t, uint16_t> channel_map_;
};

}  // namespace

Result<RecoverReport> recover(const std::string& input_path, const std::string& output_path,
                              const WriterOptions& options) {
  Result<RecoverReport> result;
  RecoverReport& r = result.value;
  detail::FileReader in;
  Status s = in.open(input_path);
  if (!s.ok()) return {s, r};
  r.input_bytes = in.size();
  std::vector<uint8_t> b;
  s = in.read(0, kMagic.size(), b, "magic");
  if (!s.ok() || !std::equal(kMagic.begin(), kMagic.end(), b.begin())) {
    return {Status::error(ErrorCode::kBadMagic, 0, input_path + " does not start with the MCAP magic"), r};
  }
  detail::RecordPrefix p;
  s = detail::read_record_prefix(in, kMagic.size(), in.size(), p);
  if (s.ok() && p.opcode != static_cast<uint8_t>(Opcode::kHeader)) {
    s = Status::error(ErrorCode::kMalformed, p.offset, "first record is not a Header");
  }
  if (!s.ok()) return {s, r};

  McapWriter out;
  s = out.open(output_path, options);
  if (!s.ok()) return {s, r};
  Rewriter rw(out);
  uint64_t pos = p.end();
  detail::LoadedChunk chunk;
  while (pos < in.size()) {
    s = detail::read_record_prefix(in, pos, in.size(), p);
    if (!s.ok()) {
      r.tail_reason = s.to_string();
      break;
    }
    const auto op = static_cast<Opcode>(p.opcode);
    if (op == Opcode::kDataEnd || op == Opcode::kFooter) break;
    if (op == Opcode::kChunk) {
      s = detail::load_chunk(in, p, 1ull << 30, true, chunk);
      std::vector<Schema> schemas;
      std::vector<Channel> channels;
      std::vector<detail::MessageRecord> msgs;
      std::vector<std::pair<int, size_t>> order;  // kind (0 schema, 1 channel, 2 message), index
      if (s.ok()) {
        s = detail::walk_chunk_records(chunk.records, p.offset, [&](uint8_t o, Cursor& c, size_t) -> Status {
          switch (static_cast<Opcode>(o)) {
            case Opcode::kSchema:
              schemas.push_back(detail::parse_schema(c));
              order.emplace_back(0, schemas.size() - 1);
              break;
            case Opcode::kChannel:
              channels.push_back(detail::parse_channel(c));
              order.emplace_back(1, channels.size() - 1);
              break;
            case Opcode::kMessage:
              msgs.push_back(detail::parse_message(c));
              order.emplace_back(2, msgs.size() - 1);
              break;
            default: break;
          }
          return c.status();
        });
      }
      if (!s.ok()) {
        // A complete record with bad content: drop this chunk, keep scanning after it.
        ++r.chunks_discarded;
        pos = p.end();
        continue;
      }
      for (const auto& [kind, i] : order) {
        Status ws;
        if (kind == 0) ws = rw.schema(schemas[i], r);
        if (kind == 1) ws = rw.channel(channels[i], r);
        if (kind == 2) {
          bool kept = false;
          ws = rw.message(msgs[i], &kept);
          if (kept) ++r.messages_kept;
        }
        if (!ws.ok()) return {ws, r};
      }
      ++r.chunks_kept;
    } else if (op == Opcode::kSchema || op == Opcode::kChannel || op == Opcode::kMessage) {
      s = in.read(p.offset + kRecordPrefix, p.length, b, detail::opcode_name(p.opcode));
      if (!s.ok()) {
        r.tail_reason = s.to_string();
        break;
      }
      Cursor c(b.data(), b.size(), p.offset + kRecordPrefix, detail::opcode_name(p.opcode));
      Status ws;
      if (op == Opcode::kSchema) {
        Schema x = detail::parse_schema(c);
        if (c.ok()) ws = rw.schema(x, r);
      } else if (op == Opcode::kChannel) {
        Channel x = detail::parse_channel(c);
        if (c.ok()) ws = rw.channel(x, r);
      } else {
        const detail::MessageRecord m = detail::parse_message(c);
        bool kept = false;
        if (c.ok()) ws = rw.message(m, &kept);
        if (kept) ++r.messages_kept;
      }
      if (!ws.ok()) return {ws, r};
      if (!c.ok()) {
        r.tail_reason = c.status().to_string();
        break;
      }
    }
    pos = p.end();
  }
  r.valid_until_offset = pos;
  // Stopping at DataEnd/Footer discards only the old summary, which is rebuilt.
  r.tail_bytes_discarded = r.tail_reason.empty() ? 0 : in.size() - pos;
  // A ros2 bag gets its `rosbag2` Metadata record anew, counting what was kept (a writer that died
  // never wrote one; an old one would count messages that were cut off).
  if (options.profile == "ros2") {
    s = write_rosbag2_metadata(out, output_path);
    if (!s.ok()) {
      out.close();
      return {s, r};
    }
  }
  s = out.close();
  if (!s.ok()) return {s, r};
  return result;
}

}  // namespace mpar::bag
