// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/logger.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "mpar/runtime/time.hpp"

namespace mpar::rt {

namespace {

LogLevel threshold() {
  static const LogLevel level = [] {
    const char* v = std::getenv("MPAR_LOG_LEVEL");
    if (!v) return LogLevel::kInfo;
    if (!std::strcmp(v, "debug")) return LogLevel::kDebug;
    if (!std::strcmp(v, "warn")) return LogLevel::kWarn;
    if (!std::strcmp(v, "error")) return LogLevel::kError;
    return LogLevel::kInfo;
  }();
  return level;
}

const char* level_name(LogLevel l) {
  switch (l) {
    case LogLevel::kDebug: return "DEBUG";
    case LogLevel::kInfo: return "INFO";
    case LogLevel::kWarn: return "WARN";
    case LogLevel::kError: return "ERROR";
    case LogLevel::kFatal: return "FATAL";
  }
  return "?";
}

void vlog(const std::string& name, LogLevel level, const char* fmt, va_list args) {
  char buf[2048];
  std::vsnprintf(buf, sizeof(buf), fmt, args);
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  std::fprintf(stderr, "[%s] [%.6f] [%s]: %s\n", level_name(level), static_cast<double>(system_now_ns()) * 1e-9,
               name.c_str(), buf);
}

}  // namespace

Logger::Logger(std::string name) : name_(std::move(name)) {}

bool Logger::enabled(LogLevel level) const { return level >= threshold(); }

#define MPAR_LOG_BODY(LEVEL)     \
  if (!enabled(LEVEL)) return;   \
  va_list args;                  \
  va_start(args, fmt);           \
  vlog(name_, LEVEL, fmt, args); \
  va_end(args)

void Logger::log(LogLevel level, const char* fmt, ...) const { MPAR_LOG_BODY(level); }
void Logger::debug(const char* fmt, ...) const { MPAR_LOG_BODY(LogLevel::kDebug); }
void Logger::info(const char* fmt, ...) const { MPAR_LOG_BODY(LogLevel::kInfo); }
void Logger::warn(const char* fmt, ...) const { MPAR_LOG_BODY(LogLevel::kWarn); }
void Logger::error(const char* fmt, ...) const { MPAR_LOG_BODY(LogLevel::kError); }

std::int64_t steady_now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

std::int64_t system_now_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace mpar::rt
