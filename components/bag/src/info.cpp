// SPDX-License-Identifier: Apache-2.0
#include <cstdio>
#include <set>
#include <sstream>

#include "mpar/bag/reader.hpp"

namespace mpar::bag {

BagInfo McapReader::info() const {
  BagInfo info;
  info.file_size_bytes = file_size_;
  info.profile = header_.profile;
  info.library = header_.library;
  info.message_count = stats_.message_count;
  info.start_time_ns = stats_.message_start_time;
  info.end_time_ns = stats_.message_end_time;
  info.duration_ns = stats_.message_end_time - stats_.message_start_time;
  info.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  info.indexed = indexed_;
  info.attachment_count = static_cast<uint32_t>(attachments_.size());
  info.metadata_count = static_cast<uint32_t>(metadata_.size());
  std::set<std::string> comp;
  for (const auto& ci : chunk_indexes_) comp.insert(ci.compression);
  info.compression.assign(comp.begin(), comp.end());
  for (const auto& [id, ch] : channels_) {
    TopicInfo t;
    t.topic = ch.topic;
    auto s = schemas_.find(ch.schema_id);
    t.type = s == schemas_.end() ? "" : s->second.name;
    t.serialization_format = ch.message_encoding;
    auto n = stats_.channel_message_counts.find(id);
    t.message_count = n == stats_.channel_message_counts.end() ? 0 : n->second;
    info.topics.push_back(std::move(t));
  }
  return info;
}

namespace {

std::string human_size(uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 4) {
    v /= 1024.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %s", v, units[u]);
  return buf;
}

std::string seconds(uint64_t ns) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%llu.%09llus", static_cast<unsigned long long>(ns / 1000000000ull),
                static_cast<unsigned long long>(ns % 1000000000ull));
  return buf;
}

}  // namespace

std::string format_info(const BagInfo& info) {
  std::ostringstream o;
  o << "Bag size:          " << human_size(info.file_size_bytes) << "\n";
  o << "Storage id:        mcap (profile " << info.profile << ", library " << info.library << ")\n";
  o << "Duration:          " << seconds(info.duration_ns) << "\n";
  o << "Start:             " << seconds(info.start_time_ns) << "\n";
  o << "End:               " << seconds(info.end_time_ns) << "\n";
  o << "Messages:          " << info.message_count << "\n";
  o << "Chunks:            " << info.chunk_count << "\n";
  o << "Compression:       ";
  for (size_t i = 0; i < info.compression.size(); ++i) {
    o << (i != 0u ? ", " : "") << (info.compression[i].empty() ? "none" : info.compression[i]);
  }
  o << (info.compression.empty() ? "none" : "") << "\n";
  o << "Index:             " << (info.indexed ? "summary" : "none (linear scan)") << "\n";
  o << "Attachments:       " << info.attachment_count << "\n";
  o << "Metadata records:  " << info.metadata_count << "\n";
  o << "Topic information: ";
  for (size_t i = 0; i < info.topics.size(); ++i) {
    const auto& t = info.topics[i];
    if (i != 0u) o << "                   ";
    o << "Topic: " << t.topic << " | Type: " << t.type << " | Count: " << t.message_count
      << " | Serialization Format: " << t.serialization_format << "\n";
  }
  if (info.topics.empty()) o << "\n";
  return o.str();
}

}  // namespace mpar::bag
