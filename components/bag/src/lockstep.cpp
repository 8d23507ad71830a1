// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/lockstep.hpp"

#include <algorithm>
#include <sstream>

namespace mpar::bag {

const char* to_string(AckKind kind) {
  switch (kind) {
    case AckKind::kAnswer: return "answer";
    case AckKind::kLate: return "late";
    case AckKind::kDuplicate: return "duplicate";
    case AckKind::kUnknown: return "unknown";
  }
  return "?";
}

LockstepBook::LockstepBook(std::size_t history_frames) : history_frames_(std::max<std::size_t>(history_frames, 1)) {}

void LockstepBook::remember(std::int64_t stamp_ns, State state) {
  auto it = states_.find(stamp_ns);
  if (it != states_.end()) {
    // The same stamp again (a looped bag): the newest frame with it is the one answers go to;
    // it keeps its place in the eviction order.
    it->second = state;
    return;
  }
  states_.emplace(stamp_ns, state);
  order_.push_back(stamp_ns);
  while (order_.size() > history_frames_) {
    states_.erase(order_.front());
    order_.pop_front();
  }
}

void LockstepBook::frame_played(std::int64_t stamp_ns) {
  if (pending_) timed_out();
  ++counts_.frames;
  remember(stamp_ns, State::kWaiting);
  pending_ = stamp_ns;
}

void LockstepBook::timed_out() {
  if (!pending_) return;
  ++counts_.timed_out;
  auto it = states_.find(*pending_);
  if (it != states_.end()) it->second = State::kTimedOut;
  pending_.reset();
}

AckKind LockstepBook::on_ack(std::int64_t stamp_ns) {
  auto it = states_.find(stamp_ns);
  if (it == states_.end()) {
    ++counts_.unknown;
    return AckKind::kUnknown;
  }
  switch (it->second) {
    case State::kWaiting:
      it->second = State::kAnswered;
      pending_.reset();
      ++counts_.answered;
      return AckKind::kAnswer;
    case State::kTimedOut:
      it->second = State::kLateAnswered;
      ++counts_.late;
      return AckKind::kLate;
    case State::kAnswered:
    case State::kLateAnswered: break;
  }
  ++counts_.duplicate;
  return AckKind::kDuplicate;
}

std::optional<std::int64_t> header_stamp_ns(const std::uint8_t* data, std::size_t size) {
  // Encapsulation header (2 bytes kind, 2 bytes options), then the body; sec and nanosec are
  // the body's first 8 bytes, 4-aligned from the body start.
  if (data == nullptr || size < 12 || data[0] != 0x00 || data[1] > 0x01) return std::nullopt;
  const bool little = data[1] == 0x01;
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const std::uint32_t byte = data[at + (little ? i : 3 - i)];
      v |= byte << (8 * i);
    }
    return v;
  };
  const auto sec = static_cast<std::int32_t>(u32(4));
  const std::uint32_t nanosec = u32(8);
  if (nanosec >= 1000000000U) return std::nullopt;
  return static_cast<std::int64_t>(sec) * 1000000000LL + nanosec;
}

bool first_field_is_header(const std::string& ros2msg_text) {
  std::istringstream in(ros2msg_text);
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    if (line.find('=') != std::string::npos) continue;  // a constant (or a dependency separator)
    std::istringstream fields(line);
    std::string type, name;
    if (!(fields >> type >> name)) continue;  // blank or comment-only line
    return type == "std_msgs/Header" || type == "std_msgs/msg/Header" || type == "Header";
  }
  return false;
}

}  // namespace mpar::bag
