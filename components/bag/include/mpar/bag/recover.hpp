// SPDX-License-Identifier: Apache-2.0
#pragma once
// Rebuilds a valid, fully indexed MCAP from a file whose writer died.

#include <cstdint>
#include <string>

#include "mpar/bag/status.hpp"
#include "mpar/bag/writer.hpp"

namespace mpar::bag {

struct RecoverReport {
  uint64_t chunks_kept = 0;
  uint64_t chunks_discarded = 0;  ///< complete records whose CRC or content failed
  uint64_t messages_kept = 0;
  uint64_t schemas_kept = 0;
  uint64_t channels_kept = 0;
  uint64_t input_bytes = 0;
  uint64_t valid_until_offset = 0;  ///< first byte not used (start of the torn tail)
  uint64_t tail_bytes_discarded = 0;
  std::string tail_reason;  ///< why scanning stopped ("" if the data section ended cleanly)
};

/// Scans `input_path` record by record, keeps every Schema, Channel, unchunked Message and every
/// chunk whose CRC checks, stops at the first torn/garbage record, and writes them to
/// `output_path` with `options` (a new summary, chunk and message indexes). Fails only when
/// the input has no valid magic + header or the output cannot be written.
Result<RecoverReport> recover(const std::string& input_path, const std::string& output_path,
                              const WriterOptions& options = {});

}  // namespace mpar::bag
