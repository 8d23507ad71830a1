// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>

#include "mpar/runtime/executable.hpp"
#include "mpar/runtime/logger.hpp"
#include "mpar/runtime/notifier.hpp"

namespace mpar::rt {

/// A periodic wall-clock (steady) timer run by the executor. Missed periods are skipped, not
/// queued, so a slow callback never causes a burst.
class Timer : public Executable {
 public:
  Timer(std::chrono::nanoseconds period, std::function<void()> callback, Logger logger,
        std::shared_ptr<Notifier> notifier);
  bool ready(std::int64_t now_ns, std::int64_t& next_deadline_ns) override;
  void execute() override;
  void cancel();
  bool cancelled() const { return cancelled_.load(); }
  std::chrono::nanoseconds period() const { return std::chrono::nanoseconds(period_ns_.load()); }
  /// Changes the period from now on: the next call comes one new period after this call (for a
  /// rate parameter changed at run time). Thread-safe; a non-positive period is refused.
  void set_period(std::chrono::nanoseconds period);

 private:
  std::atomic<std::int64_t> period_ns_;
  std::function<void()> callback_;
  Logger logger_;
  std::shared_ptr<Notifier> notifier_;
  std::atomic<std::int64_t> next_ns_;
  std::atomic<bool> cancelled_{false};
};

}  // namespace mpar::rt
