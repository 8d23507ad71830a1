// SPDX-License-Identifier: Apache-2.0
#pragma once
// Lock-step bookkeeping of the player: which played frame an answer on the ack topic belongs to.
// Frames and answers are matched by the header stamp of the frame's trigger message (the pipeline
// copies its input's stamp into what it publishes), never by counting, so an answer that comes
// after its frame timed out cannot acknowledge a later frame.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>

namespace mpar::bag {

/// What an answer was, relative to the frames played so far.
enum class AckKind {
  kAnswer,     ///< answers the frame being waited for
  kLate,       ///< answers an earlier frame that timed out
  kDuplicate,  ///< a frame that was already answered
  kUnknown,    ///< a stamp no frame (in the remembered history) carried
};

/// "answer", "late", "duplicate", "unknown".
const char* to_string(AckKind kind);

/// Frames played and answers received, by stamp. Not thread-safe: the player calls it under its
/// own mutex. A stamp played again (a looped bag) starts a new frame with that stamp.
class LockstepBook {
 public:
  struct Counts {
    std::uint64_t frames = 0;     ///< frames played
    std::uint64_t answered = 0;   ///< frames answered while they were waited for
    std::uint64_t timed_out = 0;  ///< frames that got no answer in time
    std::uint64_t late = 0;       ///< answers of timed-out frames (after their timeout)
    std::uint64_t duplicate = 0;  ///< further answers of an answered frame
    std::uint64_t unknown = 0;    ///< answers with a stamp no remembered frame carried
  };

  /// `history_frames`: how many past frames are remembered to recognise late and duplicate
  /// answers (older ones count as unknown); at least 1.
  explicit LockstepBook(std::size_t history_frames = 4096);

  /// The frame whose trigger carries `stamp_ns` is played and is waited for from now on. A
  /// previous frame still unanswered counts as timed out.
  void frame_played(std::int64_t stamp_ns);
  /// Classifies an answer; an answer of the frame waited for marks it answered.
  AckKind on_ack(std::int64_t stamp_ns);
  /// The frame waited for got no answer in time: an answer that still comes is late.
  void timed_out();

  /// True when no frame is waited for (none played yet, answered, or timed out).
  bool done_waiting() const { return !pending_; }
  /// Stamp of the frame waited for.
  std::optional<std::int64_t> pending_stamp() const { return pending_; }
  const Counts& counts() const { return counts_; }

 private:
  enum class State { kWaiting, kAnswered, kTimedOut, kLateAnswered };
  void remember(std::int64_t stamp_ns, State state);

  std::size_t history_frames_;
  std::map<std::int64_t, State> states_;  ///< per remembered stamp
  std::deque<std::int64_t> order_;        ///< remembered stamps, oldest first
  std::optional<std::int64_t> pending_;
  Counts counts_;
};

/// The header stamp (ns) of a serialized message whose first field is a std_msgs/Header: CDR
/// encapsulation (XCDR1, big or little endian) then int32 sec, uint32 nanosec. nullopt when the
/// bytes are too short, the encapsulation is another one, or nanosec is not below 1e9.
std::optional<std::int64_t> header_stamp_ns(const std::uint8_t* data, std::size_t size);

/// True when the first field (comments and constants skipped) of a ros2msg text is a
/// std_msgs/Header ("std_msgs/Header", "std_msgs/msg/Header" or "Header").
bool first_field_is_header(const std::string& ros2msg_text);

}  // namespace mpar::bag
