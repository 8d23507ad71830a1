// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/status.hpp"

namespace mpar::bag {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk: return "ok";
    case ErrorCode::kIo: return "I/O error";
    case ErrorCode::kBadMagic: return "bad magic";
    case ErrorCode::kTruncated: return "truncated";
    case ErrorCode::kMalformed: return "malformed record";
    case ErrorCode::kCrcMismatch: return "CRC mismatch";
    case ErrorCode::kUnsupported: return "unsupported";
    case ErrorCode::kLimit: return "limit exceeded";
    case ErrorCode::kInvalidArgument: return "invalid argument";
    case ErrorCode::kNotOpen: return "not open";
    case ErrorCode::kIncomplete: return "summary incomplete";
  }
  return "unknown";
}

std::string Status::to_string() const {
  if (ok()) return "ok";
  return std::string(mpar::bag::to_string(code)) + " at offset " + std::to_string(offset) + ": " + message;
}

}  // namespace mpar::bag
