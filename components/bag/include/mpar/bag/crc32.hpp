// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <cstddef>
#include <cstdint>

namespace mpar::bag {

/// CRC-32 (ISO-HDLC / zlib polynomial 0xEDB88320, as MCAP uses). Chain calls by passing the
/// previous result as `previous`: crc32(b, nb, crc32(a, na)) == crc32(a+b).
uint32_t crc32(const void* data, size_t size, uint32_t previous = 0);

}  // namespace mpar::bag
