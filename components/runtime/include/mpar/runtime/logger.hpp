// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace mpar::rt {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3, kFatal = 4 };

/// Line-oriented logger writing "[LEVEL] [seconds] [node]: message" to stderr. The threshold
/// comes from MPAR_LOG_LEVEL (debug|info|warn|error), default info.
class Logger {
 public:
  explicit Logger(std::string name);
  const std::string& name() const { return name_; }
  bool enabled(LogLevel level) const;

  void log(LogLevel level, const char* fmt, ...) const __attribute__((format(printf, 3, 4)));
  void debug(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void info(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void warn(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  void error(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));

 private:
  std::string name_;
};

}  // namespace mpar::rt
