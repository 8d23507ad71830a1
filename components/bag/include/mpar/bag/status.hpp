// SPDX-License-Identifier: Apache-2.0
#pragma once
// Status values returned by the hot path and by every reader entry point: no exceptions there.

#include <cstdint>
#include <string>
#include <utility>

namespace mpar::bag {

enum class ErrorCode {
  kOk = 0,
  kIo,           ///< open/read/write/flush failed (errno text in the message)
  kBadMagic,     ///< leading or trailing MCAP magic missing
  kTruncated,    ///< a record or field extends past the end of the file or record
  kMalformed,    ///< a record violates a rule of the specification
  kCrcMismatch,  ///< a stored CRC32 does not match the data
  kUnsupported,  ///< unknown compression or similar
  kLimit,        ///< a length exceeds a configured safety limit
  kInvalidArgument,
  kNotOpen,
  kIncomplete,  ///< legal but incomplete summary: the reader scanned the data section instead
};

const char* to_string(ErrorCode code);

/// Result of an operation; `offset` is the file offset the error refers to (0 when none).
struct Status {
  ErrorCode code = ErrorCode::kOk;
  uint64_t offset = 0;
  std::string message;

  bool ok() const { return code == ErrorCode::kOk; }
  /// "<code> at offset <n>: <message>"
  std::string to_string() const;

  static Status success() { return {}; }
  static Status error(ErrorCode code, uint64_t offset, std::string message) {
    return Status{code, offset, std::move(message)};
  }
};

/// A value or the status that prevented it.
template <class T>
struct Result {
  Status status;
  T value{};
  bool ok() const { return status.ok(); }
};

}  // namespace mpar::bag
