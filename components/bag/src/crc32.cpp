// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/crc32.hpp"

#include <array>
#include <cstring>

namespace mpar::bag {
namespace {

// Slicing-by-16: table[0] is the classic byte-wise table; table[k][b] is the CRC contribution of
// byte b followed by k zero bytes, so 16 input bytes are folded with 16 independent lookups.
constexpr size_t kSlices = 16;
using Tables = std::array<std::array<uint32_t, 256>, kSlices>;

Tables make_tables() {
  Tables t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t[0][i] = c;
  }
  for (uint32_t i = 0; i < 256; ++i) {
    for (size_t k = 1; k < kSlices; ++k) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  }
  return t;
}

const Tables& tables() {
  static const Tables t = make_tables();
  return t;
}

}  // namespace

uint32_t crc32(const void* data, size_t size, uint32_t previous) {
  const Tables& t = tables();
  const auto* p = static_cast<const uint8_t*>(data);
  uint32_t c = ~previous;
  while (size >= kSlices) {
    uint8_t b[kSlices];
    std::memcpy(b, p, kSlices);
    // The running CRC enters through the first four bytes (little-endian order).
    b[0] ^= static_cast<uint8_t>(c);
    b[1] ^= static_cast<uint8_t>(c >> 8);
    b[2] ^= static_cast<uint8_t>(c >> 16);
    b[3] ^= static_cast<uint8_t>(c >> 24);
    uint32_t r = 0;
    for (size_t j = 0; j < kSlices; ++j) r ^= t[kSlices - 1 - j][b[j]];
    c = r;
    p += kSlices;
    size -= kSlices;
  }
  while (size-- > 0) c = t[0][(c ^ *p++) & 0xFFu] ^ (c >> 8);
  return ~c;
}

}  // namespace mpar::bag
