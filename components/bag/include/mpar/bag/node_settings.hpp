// SPDX-License-Identifier: Apache-2.0
#pragma once
// Settings of the recorder and player nodes (src/nodes/), with their parameter tables, and the
// parts of the nodes' behaviour their live settings change: the recording limits and the
// playback clock. Middleware-free, so that both are tested without a node.

#include <cstdint>
#include <string>
#include <vector>

#include <mpar/params/param_table.hpp>

#include "mpar/bag/writer.hpp"

namespace mpar::bag {

/// The recorder node's settings.
struct RecorderSettings {
  std::string output;               ///< "" = mpar_bag_<date>_<time>.mcap in the working directory
  std::vector<std::string> topics;  ///< recorded topics (resolved against the node's namespace)
  bool all = false;                 ///< every discovered topic whose type the message table knows
  Compression compression = Compression::kZstd;
  /// zstd -3: 1280x720 bgr8 + 640x576 clouds at 30 Hz keep up on 2 cores with room to spare
  /// (level 1 packs 12 % tighter but runs at the limit; see mpar_record_bench in the README).
  int compression_level = -3;
  std::int64_t chunk_size_bytes = 4 << 20;
  int compression_threads = 0;    ///< 0: the writer's thread compresses; more: zstd's own workers
  double max_duration_s = 0.0;    ///< close after this long (0 = no limit)
  std::int64_t max_messages = 0;  ///< close after this many messages (0 = no limit)
  std::string stop_topic;         ///< close after stop_count messages on this topic ("" = none)
  std::int64_t stop_count = 0;
  bool shutdown_when_done = true;  ///< ask the process to exit when a limit closed the bag
  double progress_interval_s = 1.0;

  /// The writer's options: these settings, compression on the writer's background thread.
  WriterOptions writer_options() const;
  /// Throws std::invalid_argument listing every rule of recorder_parameters() broken and the
  /// cross-field rules (topics or all; stop_topic and stop_count together), after `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of RecorderSettings.
const params::Table<RecorderSettings>& recorder_parameters();

/// Whether a recording has reached a limit of `s` (max_duration_s, max_messages, stop_count)
/// after `elapsed_s`, `messages` written and `stop_seen` messages on the stop topic.
bool recording_limit_reached(const RecorderSettings& s, double elapsed_s, std::uint64_t messages,
                             std::uint64_t stop_seen);
/// Whether any limit is set (then reaching it may end the process, see shutdown_when_done).
bool recording_limited(const RecorderSettings& s);

/// The player node's settings.
struct PlayerSettings {
  std::string bag;    ///< required
  double rate = 1.0;  ///< real time scaled by this (not in lock-step)
  bool loop = false;
  double start_offset_s = 0.0;                    ///< from the first message's log time
  std::vector<std::string> topics;                ///< played topics; empty = every playable one
  bool publish_clock = false;                     ///< /clock from each message's log time
  std::vector<std::string> wait_for_subscribers;  ///< played topics that need a subscriber before playing
  double wait_for_subscribers_timeout_s = 10.0;
  std::string lockstep_trigger_topic;  ///< lock-step: the message that starts a frame ("" = real time)
  std::string lockstep_ack_topic;      ///< lock-step: where the pipeline answers a frame
  std::string lockstep_ack_type = "sensor_msgs/msg/Image";
  double lockstep_timeout_s = 5.0;    ///< lock-step: wait this long for an answer
  std::string lockstep_status_topic;  ///< lock-step events as diagnostic_msgs/DiagnosticArray ("" = none)
  bool shutdown_when_done = true;     ///< ask the process to exit after the last message
  double progress_interval_s = 1.0;

  /// Throws std::invalid_argument listing every rule of player_parameters() broken and the
  /// cross-field rules (a bag named; trigger and ack topic together), after `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of PlayerSettings.
const params::Table<PlayerSettings>& player_parameters();

/// When a bag message is due on the wall clock while playing at a rate that may change during
/// the playback: at a rate change the log time due at that moment stays due then, and the rest
/// of the timeline runs at the new rate. Not thread-safe (the player calls it under its mutex).
class PlaybackClock {
 public:
  /// Throws std::invalid_argument unless rate > 0 and finite.
  explicit PlaybackClock(double rate = 1.0);

  /// Starts the timeline: log time `log_ns` is due at steady time `wall_ns`.
  void start(std::int64_t wall_ns, std::uint64_t log_ns);
  /// Steady time at which log time `log_ns` is due.
  std::int64_t due_wall_ns(std::uint64_t log_ns) const;
  /// From steady time `now_ns` on, play at `rate`. Throws std::invalid_argument unless rate > 0
  /// and finite (the clock is then unchanged).
  void set_rate(double rate, std::int64_t now_ns);
  double rate() const { return rate_; }

 private:
  double rate_;
  std::int64_t anchor_wall_ns_ = 0;  ///< anchor_log_ns_ is due then
  std::uint64_t anchor_log_ns_ = 0;
};

}  // namespace mpar::bag
