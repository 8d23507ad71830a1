// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/timer.hpp"

#include <exception>
#include <stdexcept>

#include "mpar/runtime/time.hpp"

namespace mpar::rt {

Timer::Timer(std::chrono::nanoseconds period, std::function<void()> callback, Logger logger,
             std::shared_ptr<Notifier> notifier)
    : period_ns_(period.count()),
      callback_(std::move(callback)),
      logger_(std::move(logger)),
      notifier_(std::move(notifier)),
      next_ns_(steady_now_ns() + period.count()) {}

bool Timer::ready(std::int64_t now_ns, std::int64_t& next_deadline_ns) {
  if (cancelled_.load()) return false;
  const std::int64_t next = next_ns_.load();
  if (now_ns >= next) return true;
  next_deadline_ns = std::min(next_deadline_ns, next);
  return false;
}

void Timer::execute() {
  const std::int64_t now = steady_now_ns();
  const std::int64_t period_ns = period_ns_.load();
  std::int64_t next = next_ns_.load() + period_ns;
  if (next <= now) next = now + period_ns;  // fell behind: skip, don't burst
  next_ns_.store(next);
  try {
    callback_();
  } catch (const std::exception& e) {
    logger_.error("timer callback threw: %s", e.what());
  } catch (...) {
    logger_.error("timer callback threw a non-standard exception");
  }
}

void Timer::set_period(std::chrono::nanoseconds period) {
  if (period.count() <= 0) throw std::invalid_argument("timer period must be > 0 ns");
  period_ns_.store(period.count());
  next_ns_.store(steady_now_ns() + period.count());
  notifier_->notify();  // the executor may be waiting for the old deadline
}

void Timer::cancel() {
  cancelled_.store(true);
  notifier_->notify();
}

}  // namespace mpar::rt
