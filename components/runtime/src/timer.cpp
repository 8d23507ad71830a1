#include "mpar/runtime/timer.hpp"

#include <exception>

#include "mpar/runtime/time.hpp"

namespace mpar::rt {

Timer::Timer(std::chrono::nanoseconds period, std::function<void()> callback, Logger logger,
             std::shared_ptr<Notifier> notifier)
    : period_(period),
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
  std::int64_t next = next_ns_.load() + period_.count();
  if (next <= now) next = now + period_.count();  // fell behind: skip, don't burst
  next_ns_.store(next);
  try {
    callback_();
  } catch (const std::exception& e) {
    logger_.error("timer callback threw: %s", e.what());
  } catch (...) {
    logger_.error("timer callback threw a non-standard exception");
  }
}

void Timer::cancel() {
  cancelled_.store(true);
  notifier_->notify();
}

}  // namespace mpar::rt
