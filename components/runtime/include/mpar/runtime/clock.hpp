// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <cstdint>

#include "mpar/runtime/time.hpp"

namespace mpar::rt {

/// A node's clock: system time, or simulated time taken from the `clock` topic when the node's
/// `use_sim_time` parameter is true (ROS 2 semantics: zero until the first clock message).
class Clock {
 public:
  explicit Clock(bool use_sim_time) : use_sim_time_(use_sim_time) {}
  bool use_sim_time() const { return use_sim_time_; }
  Time now() const { return use_sim_time_ ? Time{sim_ns_.load()} : Time{system_now_ns()}; }
  void set_sim_time(Time t) { sim_ns_.store(t.ns); }

 private:
  bool use_sim_time_;
  std::atomic<std::int64_t> sim_ns_{0};
};

}  // namespace mpar::rt
