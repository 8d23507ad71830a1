// SPDX-License-Identifier: Apache-2.0
#pragma once
// Rate-limited warnings for the node side: bad input must be named, but must not flood the log.

#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include <mpar/runtime/logger.hpp>

namespace mpar::node_common {

/// Warnings of one kind at most once per second (bad input must not flood the log).
class LimitedLog {
 public:
  explicit LimitedLog(const rt::Logger& logger) : logger_(logger) {}
  /// Logs `text` under `key` unless the same key was logged less than a second ago; the next one
  /// after that says how many were left out.
  void warn(const std::string& key, const std::string& text);

 private:
  const rt::Logger& logger_;
  std::map<std::string, std::pair<std::int64_t, std::uint64_t>> last_;  // key -> (time, suppressed)
};

}  // namespace mpar::node_common
