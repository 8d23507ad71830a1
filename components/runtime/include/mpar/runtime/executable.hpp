// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>

namespace mpar::rt {

/// Something an executor runs: a subscription with queued messages or a due timer. One
/// executable never runs on two threads at once.
class Executable {
 public:
  virtual ~Executable() = default;
  /// True if there is work now; otherwise may lower `next_deadline_ns` (steady clock) to when
  /// there will be.
  virtual bool ready(std::int64_t now_ns, std::int64_t& next_deadline_ns) = 0;
  /// Runs one unit of work. Must not throw.
  virtual void execute() = 0;

  std::atomic<bool> running{false};
};

}  // namespace mpar::rt
