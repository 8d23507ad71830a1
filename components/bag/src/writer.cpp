// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/writer.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "compression.hpp"
#include "mpar/bag/crc32.hpp"
#include "record_codec.hpp"

namespace mpar::bag {

using detail::Bytes;

const char* compression_name(Compression compression) {
  switch (compression) {
    case Compression::kNone: return "";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
  }
  return "";
}

void WriterOptions::validate() const {
  std::string errors;
  auto add = [&](const std::string& e) { errors += (errors.empty() ? "" : "; ") + e; };
  if (profile.empty()) add("profile: must not be empty (rosbag2 uses \"ros2\")");
  if (chunk_size_bytes < 1024 || chunk_size_bytes > (1ull << 30)) {
    add("chunk_size_bytes: must be in [1024, 1 GiB], got " + std::to_string(chunk_size_bytes));
  }
  if (compression == Compression::kZstd && (compression_level < -7 || compression_level > 19)) {
    add("compression_level: zstd level must be in [-7, 19], got " + std::to_string(compression_level));
  }
  if (compression_threads < 0 || compression_threads > 16) {
    add("compression_threads: must be in [0, 16], got " + std::to_string(compression_threads));
  }
  if (max_queued_chunks < 1 || max_queued_chunks > 64) {
    add("max_queued_chunks: must be in [1, 64], got " + std::to_string(max_queued_chunks));
  }
  if (!errors.empty()) throw std::invalid_argument("mpar::bag::WriterOptions: " + errors);
}

namespace {

// One unit of file output, processed strictly in submission order.
struct Job {
  bool is_chunk = false;
  Bytes bytes;  // raw record bytes, or the chunk's uncompressed records
  uint64_t start_time = 0;
  uint64_t end_time = 0;
  uint64_t message_count = 0;
  uint32_t crc = 0;  // of `bytes`, kept up to date by write() so the caller's core shares the work
  std::map<uint16_t, std::vector<MessageIndexEntry>> index;
  std::string metadata_name;  // non-empty: `bytes` is one Metadata record, indexed in the summary
};

struct MetadataIndexEntry {
  uint64_t offset = 0;
  uint64_t length = 0;  // whole record incl. opcode and length prefix
  std::string name;
};

}  // namespace

struct McapWriter::Impl {
  Impl(const WriterOptions& o) : options(o), compressor(o.compression, o.compression_level, o.compression_threads) {}

  // --- owned by the caller thread ---
  Job current;  // the chunk being filled
  std::vector<Schema> schemas;
  std::vector<Channel> channels;

  // --- owned by whoever processes jobs (the caller, or the background thread) ---
  const WriterOptions options;
  std::FILE* file = nullptr;
  std::string path;
  uint32_t data_crc = 0;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndexEntry> metadata_indexes;
  detail::Compressor compressor;
  Bytes compressed;
  Bytes scratch;
  std::atomic<uint64_t> file_offset{0};
  std::atomic<uint32_t> completed_chunks{0};
  std::atomic<uint64_t> completed_messages{0};

  // --- shared, under mutex ---
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<Job> queue;
  std::vector<Bytes> free_buffers;
  bool stop = false;
  bool busy = false;
  Status failed;
  std::thread worker;

  Status io_error(const std::string& what) {
    return Status::error(ErrorCode::kIo, file_offset.load(), what + " " + path + " failed: " + std::strerror(errno));
  }

  Status write_raw(const uint8_t* data, size_t size) {
    if (size == 0) return {};
    if (std::fwrite(data, 1, size, file) != size) return io_error("write to");
    if (options.compute_data_crc) data_crc = crc32(data, size, data_crc);
    file_offset += size;
    return {};
  }

  Status write_chunk(Job& job) {
    const uint32_t crc = job.crc;
    const Bytes* payload = &job.bytes;
    if (options.compression != Compression::kNone) {
      Status s = compressor.compress(job.bytes.data(), job.bytes.size(), compressed);
      if (!s.ok()) return Status::error(ErrorCode::kIo, file_offset.load(), s.message);
      payload = &compressed;
    }
    ChunkIndex ci;
    ci.message_start_time = job.start_time;
    ci.message_end_time = job.end_time;
    ci.chunk_start_offset = file_offset.load();
    ci.compression = compression_name(options.compression);
    ci.compressed_size = payload->size();
    ci.uncompressed_size = job.bytes.size();
    scratch.clear();
    detail::encode_chunk_prefix(scratch, job.start_time, job.end_time, job.bytes.size(), crc, ci.compression,
                                payload->size());
    Status s = write_raw(scratch.data(), scratch.size());
    if (s.ok()) s = write_raw(payload->data(), payload->size());
    if (!s.ok()) return s;
    ci.chunk_length = file_offset.load() - ci.chunk_start_offset;
    scratch.clear();
    for (auto& [id, entries] : job.index) {
      std::stable_sort(entries.begin(), entries.end(),
                       [](const MessageIndexEntry& a, const MessageIndexEntry& b) { return a.log_time < b.log_time; });
      ci.message_index_offsets[id] = file_offset.load() + scratch.size();
      detail::encode_message_index(scratch, id, entries);
    }
    ci.message_index_length = scratch.size();
    s = write_raw(scratch.data(), scratch.size());
    if (!s.ok()) return s;
    chunk_indexes.push_back(std::move(ci));
    return {};
  }

  // Writes one job and flushes: a completed chunk is then in the kernel and survives SIGKILL.
  Status process(Job& job) {
    if (!job.metadata_name.empty())
      metadata_indexes.push_back({file_offset.load(), job.bytes.size(), job.metadata_name});
    Status s = job.is_chunk ? write_chunk(job) : write_raw(job.bytes.data(), job.bytes.size());
    if (s.ok() && std::fflush(file) != 0) s = io_error("flush of");
    if (s.ok() && job.is_chunk) {
      completed_messages += job.message_count;
      ++completed_chunks;
    }
    return s;
  }

  void run() {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      cv.wait(lock, [&] { return stop || !queue.empty(); });
      if (queue.empty()) return;
      Job job = std::move(queue.front());
      queue.pop_front();
      busy = true;
      const bool skip = !failed.ok();
      lock.unlock();
      Status s = skip ? Status{} : process(job);
      job.bytes.clear();
      lock.lock();
      busy = false;
      if (!s.ok() && failed.ok()) failed = s;
      if (job.is_chunk) free_buffers.push_back(std::move(job.bytes));
      cv.notify_all();
    }
  }

  // Processes inline, or queues for the background thread (waiting while the queue is full).
  Status submit(Job job) {
    if (!options.background_thread) {
      Status s = process(job);
      if (job.is_chunk) {
        job.bytes.clear();
        free_buffers.push_back(std::move(job.bytes));
      }
      return s;
    }
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return !failed.ok() || static_cast<int>(queue.size()) < options.max_queued_chunks; });
    if (!failed.ok()) return failed;
    queue.push_back(std::move(job));
    cv.notify_all();
    return {};
  }

  Status drain() {
    if (!options.background_thread) return {};
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return queue.empty() && !busy; });
    return failed;
  }

  Status background_status() {
    if (!options.background_thread) return {};
    std::lock_guard<std::mutex> lock(mutex);
    return failed;
  }

  Bytes take_buffer() {
    std::lock_guard<std::mutex> lock(mutex);
    if (free_buffers.empty()) return {};
    Bytes b = std::move(free_buffers.back());
    free_buffers.pop_back();
    return b;
  }

  void stop_worker() {
    if (!worker.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    cv.notify_all();
    worker.join();
  }
};

McapWriter::McapWriter() = default;

McapWriter::~McapWriter() {
  if (is_open()) close();
}

bool McapWriter::is_open() const { return impl_ != nullptr && impl_->file != nullptr; }
uint32_t McapWriter::completed_chunks() const { return impl_ ? impl_->completed_chunks.load() : 0; }
uint64_t McapWriter::completed_messages() const { return impl_ ? impl_->completed_messages.load() : 0; }
uint64_t McapWriter::bytes_written() const { return impl_ ? impl_->file_offset.load() : 0; }

Status McapWriter::fail(Status status) {
  if (impl_->options.background_thread) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->failed.ok()) impl_->failed = status;
    return impl_->failed;
  }
  if (impl_->failed.ok()) impl_->failed = status;
  return impl_->failed;
}

Status McapWriter::open(const std::string& path, const WriterOptions& options) {
  options.validate();
  if (is_open()) return Status::error(ErrorCode::kInvalidArgument, 0, "writer already open on " + impl_->path);
  options_ = options;
  stats_ = {};
  impl_ = std::make_unique<Impl>(options_);
  Impl& m = *impl_;
  m.path = path;
  m.file = std::fopen(path.c_str(), "wb");
  if (m.file == nullptr) {
    return Status::error(ErrorCode::kIo, 0, "cannot create " + path + ": " + std::strerror(errno));
  }
  m.current.bytes.reserve(static_cast<size_t>(options_.chunk_size_bytes) + 4096);
  Job head;
  head.bytes.assign(kMagic.begin(), kMagic.end());
  detail::encode_header(head.bytes, Header{options_.profile, options_.library});
  Status s = m.process(head);
  if (!s.ok()) {
    std::fclose(m.file);
    m.file = nullptr;
    return s;
  }
  if (options_.background_thread) m.worker = std::thread([&m] { m.run(); });
  return {};
}

Result<uint16_t> McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (!is_open()) return {Status::error(ErrorCode::kNotOpen, 0, "add_schema: writer not open"), 0};
  Impl& m = *impl_;
  if (Status f = m.background_status(); !f.ok()) return {f, 0};
  if (!m.options.background_thread && !m.failed.ok()) return {m.failed, 0};
  if (m.schemas.size() >= 0xFFFE) {
    return {Status::error(ErrorCode::kLimit, 0, "add_schema: more than 65534 schemas"), 0};
  }
  Schema sc{static_cast<uint16_t>(m.schemas.size() + 1), name, encoding, data};
  Job job;
  detail::encode_schema(job.bytes, sc);
  Status s = m.submit(std::move(job));
  if (!s.ok()) return {fail(s), 0};
  m.schemas.push_back(std::move(sc));
  stats_.schema_count = static_cast<uint16_t>(m.schemas.size());
  return {{}, m.schemas.back().id};
}

Result<uint16_t> McapWriter::add_channel(const std::string& topic, uint16_t schema_id,
                                         const std::string& message_encoding,
                                         const std::map<std::string, std::string>& metadata) {
  if (!is_open()) return {Status::error(ErrorCode::kNotOpen, 0, "add_channel: writer not open"), 0};
  Impl& m = *impl_;
  if (Status f = m.background_status(); !f.ok()) return {f, 0};
  if (!m.options.background_thread && !m.failed.ok()) return {m.failed, 0};
  if (schema_id > m.schemas.size()) {
    return {Status::error(ErrorCode::kInvalidArgument, 0,
                          "add_channel(" + topic + "): schema id " + std::to_string(schema_id) + " was not added"),
            0};
  }
  if (m.channels.size() >= 0xFFFF) {
    return {Status::error(ErrorCode::kLimit, 0, "add_channel: more than 65535 channels"), 0};
  }
  Channel c{static_cast<uint16_t>(m.channels.size()), schema_id, topic, message_encoding, metadata};
  Job job;
  detail::encode_channel(job.bytes, c);
  Status s = m.submit(std::move(job));
  if (!s.ok()) return {fail(s), 0};
  m.channels.push_back(std::move(c));
  stats_.channel_count = static_cast<uint32_t>(m.channels.size());
  return {{}, m.channels.back().id};
}

Status McapWriter::write_metadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  if (!is_open()) return Status::error(ErrorCode::kNotOpen, 0, "write_metadata: writer not open");
  Impl& m = *impl_;
  if (Status f = m.background_status(); !f.ok()) return f;
  if (!m.options.background_thread && !m.failed.ok()) return m.failed;
  if (name.empty()) {
    return Status::error(ErrorCode::kInvalidArgument, 0,
                         "write_metadata: name must not be empty (the summary indexes it by name)");
  }
  Job job;
  detail::encode_metadata(job.bytes, name, metadata);
  job.metadata_name = name;
  Status s = m.submit(std::move(job));
  if (!s.ok()) return fail(s);
  ++stats_.metadata_count;
  return {};
}

const std::vector<Schema>& McapWriter::schemas() const {
  static const std::vector<Schema> kNone;
  return impl_ ? impl_->schemas : kNone;
}

const std::vector<Channel>& McapWriter::channels() const {
  static const std::vector<Channel> kNone;
  return impl_ ? impl_->channels : kNone;
}

Status McapWriter::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                         const uint8_t* data, size_t size) {
  if (!is_open()) return Status::error(ErrorCode::kNotOpen, 0, "write: writer not open");
  Impl& m = *impl_;
  if (!m.options.background_thread && !m.failed.ok()) return m.failed;
  if (channel_id >= m.channels.size()) {
    return Status::error(ErrorCode::kInvalidArgument, 0,
                         "write: channel id " + std::to_string(channel_id) + " was not added");
  }
  Job& ch = m.current;
  if (ch.message_count == 0) {
    ch.start_time = log_time_ns;
    ch.end_time = log_time_ns;
  } else {
    ch.start_time = std::min(ch.start_time, log_time_ns);
    ch.end_time = std::max(ch.end_time, log_time_ns);
  }
  const size_t at = ch.bytes.size();
  ch.index[channel_id].push_back({log_time_ns, at});
  detail::encode_message(ch.bytes, channel_id, sequence, log_time_ns, publish_time_ns, data, size);
  ch.crc = crc32(ch.bytes.data() + at, ch.bytes.size() - at, ch.crc);
  ++ch.message_count;

  if (stats_.message_count == 0) {
    stats_.message_start_time = log_time_ns;
    stats_.message_end_time = log_time_ns;
  } else {
    stats_.message_start_time = std::min(stats_.message_start_time, log_time_ns);
    stats_.message_end_time = std::max(stats_.message_end_time, log_time_ns);
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (ch.bytes.size() >= options_.chunk_size_bytes) return flush_chunk();
  if (m.options.background_thread) return m.background_status();
  return {};
}

Status McapWriter::flush_chunk() {
  if (!is_open()) return Status::error(ErrorCode::kNotOpen, 0, "flush_chunk: writer not open");
  Impl& m = *impl_;
  if (!m.options.background_thread && !m.failed.ok()) return m.failed;
  if (m.current.message_count == 0) return m.background_status();
  Job full = std::move(m.current);
  full.is_chunk = true;
  m.current = Job{};
  m.current.bytes = m.take_buffer();
  m.current.bytes.reserve(static_cast<size_t>(options_.chunk_size_bytes) + 4096);
  ++stats_.chunk_count;
  Status s = m.submit(std::move(full));
  return s.ok() ? Status{} : fail(s);
}

Status McapWriter::close() {
  if (!is_open()) return Status::error(ErrorCode::kNotOpen, 0, "close: writer not open");
  Impl& m = *impl_;
  Status s = flush_chunk();
  Status d = m.drain();
  if (s.ok()) s = d;
  m.stop_worker();
  if (s.ok()) s = m.failed;
  if (s.ok()) {
    Bytes rec;
    detail::encode_data_end(rec, options_.compute_data_crc ? m.data_crc : 0);
    s = m.write_raw(rec.data(), rec.size());
  }
  if (s.ok()) {
    Statistics st = stats_;
    st.chunk_count = static_cast<uint32_t>(m.chunk_indexes.size());
    const uint64_t summary_start = m.file_offset.load();
    Bytes sum;
    std::vector<SummaryOffset> groups;
    auto group = [&](Opcode op, auto&& emit) {
      const uint64_t start = sum.size();
      emit();
      if (sum.size() > start) groups.push_back({static_cast<uint8_t>(op), summary_start + start, sum.size() - start});
    };
    group(Opcode::kSchema, [&] {
      for (const auto& x : m.schemas) detail::encode_schema(sum, x);
    });
    group(Opcode::kChannel, [&] {
      for (const auto& x : m.channels) detail::encode_channel(sum, x);
    });
    group(Opcode::kStatistics, [&] { detail::encode_statistics(sum, st); });
    group(Opcode::kChunkIndex, [&] {
      for (const auto& x : m.chunk_indexes) detail::encode_chunk_index(sum, x);
    });
    group(Opcode::kMetadataIndex, [&] {
      for (const auto& x : m.metadata_indexes) detail::encode_metadata_index(sum, x.offset, x.length, x.name);
    });
    const uint64_t summary_offset_start = summary_start + sum.size();
    for (const auto& g : groups) detail::encode_summary_offset(sum, g);
    detail::encode_footer(sum, Footer{summary_start, summary_offset_start, 0});
    // The summary CRC covers everything from summary_start through footer.summary_offset_start.
    const uint32_t crc = crc32(sum.data(), sum.size() - 4);
    for (size_t i = 0; i < 4; ++i) sum[sum.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
    sum.insert(sum.end(), kMagic.begin(), kMagic.end());
    s = m.write_raw(sum.data(), sum.size());
  }
  if (std::fclose(m.file) != 0 && s.ok()) s = m.io_error("close of");
  m.file = nullptr;
  return s;
}

}  // namespace mpar::bag
