// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>

#include <builtin_interfaces/msg/Time.h>

namespace mpar::rt {

/// A point in time in nanoseconds on some clock (system, steady or simulated).
struct Time {
  std::int64_t ns = 0;

  static Time from_msg(const builtin_interfaces::msg::Time& t) {
    return {static_cast<std::int64_t>(t.sec()) * 1000000000LL + t.nanosec()};
  }
  builtin_interfaces::msg::Time to_msg() const {
    builtin_interfaces::msg::Time t;
    std::int64_t sec = ns / 1000000000LL;
    std::int64_t rem = ns % 1000000000LL;
    if (rem < 0) {
      rem += 1000000000LL;
      --sec;
    }
    t.sec(static_cast<std::int32_t>(sec));
    t.nanosec(static_cast<std::uint32_t>(rem));
    return t;
  }
  double seconds() const { return static_cast<double>(ns) * 1e-9; }
  friend bool operator<(Time a, Time b) { return a.ns < b.ns; }
  friend bool operator==(Time a, Time b) { return a.ns == b.ns; }
};

/// Monotonic clock for measuring durations, comparable across processes of one machine.
std::int64_t steady_now_ns();
/// Wall clock (CLOCK_REALTIME).
std::int64_t system_now_ns();

}  // namespace mpar::rt
