// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/node_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpar::bag {

namespace {

constexpr double kMaxCount = 2147483647.0;  // the limits are counted in 32-bit ints by ROS 2 tools

}  // namespace

const params::Table<RecorderSettings>& recorder_parameters() {
  using S = RecorderSettings;
  static const params::Table<S> table = {
      params::field("output", &S::output, "", "bag file written (\"\" = mpar_bag_<date>_<time>.mcap here)"),
      params::field("topics", &S::topics, "", "topics recorded (relative names: in the node's namespace)"),
      params::field("all", &S::all, "", "record every discovered topic whose type the message table knows"),
      params::choice("compression", &S::compression,
                     {{"none", Compression::kNone}, {"zstd", Compression::kZstd}, {"lz4", Compression::kLz4}},
                     "chunk compression: zstd packs tightest, lz4 costs the least CPU"),
      params::field("compression_level", &S::compression_level, "",
                    "zstd level (negative = fast levels): smaller files against CPU; -3 keeps up with 720p + clouds "
                    "at 30 Hz on 2 cores")
          .range(-7, 19),
      params::field("chunk_size_bytes", &S::chunk_size_bytes, "B",
                    "a chunk is closed at this uncompressed size: a crash loses at most the open chunk")
          .range(1024, 1 << 30),
      params::field("compression_threads", &S::compression_threads, "",
                    "zstd workers per chunk (0 = the writer's thread compresses)")
          .range(0, 16),
      params::field("max_duration_s", &S::max_duration_s, "s", "close the bag after this long (0 = no limit)")
          .range(0.0, 1e7)
          .live(),
      params::field("max_messages", &S::max_messages, "", "close the bag after this many messages (0 = no limit)")
          .range(0, kMaxCount)
          .live(),
      params::field("stop_topic", &S::stop_topic, "", "close the bag after stop_count messages on this topic"),
      params::field("stop_count", &S::stop_count, "", "messages on stop_topic that close the bag (0 = none)")
          .range(0, kMaxCount),
      params::field("shutdown_when_done", &S::shutdown_when_done, "",
                    "ask the process to exit when a limit closed the bag"),
      params::field("progress_interval_s", &S::progress_interval_s, "s",
                    "period of the progress line and the duration check")
          .range(0.05, 3600.0),
  };
  return table;
}

WriterOptions RecorderSettings::writer_options() const {
  WriterOptions w;
  w.compression = compression;
  w.compression_level = compression_level;
  w.chunk_size_bytes = static_cast<std::uint64_t>(chunk_size_bytes);
  w.compression_threads = compression_threads;
  // write() only copies: the subscription threads never wait for compression or the disk.
  w.background_thread = true;
  w.max_queued_chunks = 4;
  return w;
}

void RecorderSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(recorder_parameters(), *this);
  if (topics.empty() && !all) errors.push_back("topics = [], all = false: give 'topics' or set 'all: true'");
  if (stop_topic.empty() != (stop_count == 0)) {
    errors.push_back("stop_topic = \"" + stop_topic + "\", stop_count = " + std::to_string(stop_count) +
                     ": stop_topic and stop_count go together");
  }
  params::throw_if_any(source.empty() ? "recorder settings" : source, errors);
}

bool recording_limit_reached(const RecorderSettings& s, double elapsed_s, std::uint64_t messages,
                             std::uint64_t stop_seen) {
  return (s.max_duration_s > 0.0 && elapsed_s >= s.max_duration_s) ||
         (s.max_messages > 0 && messages >= static_cast<std::uint64_t>(s.max_messages)) ||
         (s.stop_count > 0 && stop_seen >= static_cast<std::uint64_t>(s.stop_count));
}

bool recording_limited(const RecorderSettings& s) {
  return s.max_duration_s > 0.0 || s.max_messages > 0 || s.stop_count > 0;
}

const params::Table<PlayerSettings>& player_parameters() {
  using S = PlayerSettings;
  static const params::Table<S> table = {
      params::field("bag", &S::bag, "", "MCAP file played (ours or rosbag2's); required"),
      params::field("rate", &S::rate, "", "real time scaled by this; a change keeps the position (not in lock-step)")
          .range(1e-3, 1e3)
          .live(),
      params::field("loop", &S::loop, "", "start again after the last message").live(),
      params::field("start_offset_s", &S::start_offset_s, "s", "skip this much of the bag's start").range(0.0, 1e9),
      params::field("topics", &S::topics, "", "topics played (empty = every playable one)"),
      params::field("publish_clock", &S::publish_clock, "", "publish /clock from each message's log time"),
      params::field("wait_for_subscribers", &S::wait_for_subscribers, "",
                    "played topics that must have a subscriber before playing starts"),
      params::field("wait_for_subscribers_timeout_s", &S::wait_for_subscribers_timeout_s, "s",
                    "then play anyway; also the wait for the ack topic's publisher")
          .range(0.0, 3600.0),
      params::field("lockstep_trigger_topic", &S::lockstep_trigger_topic, "",
                    "lock-step: the topic whose message starts a frame (\"\" = real time)"),
      params::field("lockstep_ack_topic", &S::lockstep_ack_topic, "",
                    "lock-step: the pipeline's answer to a frame (same header stamp)"),
      params::field("lockstep_ack_type", &S::lockstep_ack_type, "",
                    "lock-step: the answer's type; must start with a std_msgs/Header"),
      params::field("lockstep_timeout_s", &S::lockstep_timeout_s, "s",
                    "lock-step: wait this long for an answer, then go on (a later answer counts as late)")
          .range(0.01, 600.0)
          .live(),
      params::field("lockstep_status_topic", &S::lockstep_status_topic, "",
                    "lock-step events as diagnostic_msgs/DiagnosticArray (\"\" = none)"),
      params::field("shutdown_when_done", &S::shutdown_when_done, "", "ask the process to exit after the last message"),
      params::field("progress_interval_s", &S::progress_interval_s, "s", "period of the progress line")
          .range(0.05, 3600.0),
  };
  return table;
}

void PlayerSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(player_parameters(), *this);
  if (bag.empty()) errors.push_back("bag = \"\": parameter 'bag' is required");
  if (lockstep_trigger_topic.empty() != lockstep_ack_topic.empty()) {
    errors.push_back("lockstep_trigger_topic = \"" + lockstep_trigger_topic + "\", lockstep_ack_topic = \"" +
                     lockstep_ack_topic + "\": lockstep_trigger_topic and lockstep_ack_topic go together");
  }
  params::throw_if_any(source.empty() ? "player settings" : source, errors);
}

namespace {

double checked_rate(double rate) {
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    throw std::invalid_argument("playback rate must be > 0 and finite, got " + std::to_string(rate));
  }
  return rate;
}

}  // namespace

PlaybackClock::PlaybackClock(double rate) : rate_(checked_rate(rate)) {}

void PlaybackClock::start(std::int64_t wall_ns, std::uint64_t log_ns) {
  anchor_wall_ns_ = wall_ns;
  anchor_log_ns_ = log_ns;
}

std::int64_t PlaybackClock::due_wall_ns(std::uint64_t log_ns) const {
  // A signed difference: a message before the anchor (played late) is due in the past.
  const auto ahead_ns = static_cast<std::int64_t>(log_ns - anchor_log_ns_);
  return anchor_wall_ns_ + static_cast<std::int64_t>(static_cast<double>(ahead_ns) / rate_);
}

void PlaybackClock::set_rate(double rate, std::int64_t now_ns) {
  const double next = checked_rate(rate);
  // The log time due now becomes the anchor, so the position does not jump.
  const double played_ns = static_cast<double>(now_ns - anchor_wall_ns_) * rate_;
  anchor_log_ns_ += static_cast<std::uint64_t>(static_cast<std::int64_t>(played_ns));
  anchor_wall_ns_ = now_ns;
  rate_ = next;
}

}  // namespace mpar::bag
