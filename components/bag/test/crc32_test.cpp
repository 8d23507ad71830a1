// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mpar/bag/crc32.hpp"

namespace mpar::bag {

TEST(Crc32, StandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(s.data(), s.size()), 0xCBF43926u);  // CRC-32/ISO-HDLC check value
  EXPECT_EQ(crc32(nullptr, 0), 0u);
  const std::string fox = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(crc32(fox.data(), fox.size()), 0x414FA339u);
}

TEST(Crc32, ChainingEqualsWholeForEverySplit) {
  std::string s;
  for (int i = 0; i < 100; ++i) s.push_back(static_cast<char>(i * 37));
  const uint32_t whole = crc32(s.data(), s.size());
  for (size_t k = 0; k <= s.size(); ++k) {
    EXPECT_EQ(crc32(s.data() + k, s.size() - k, crc32(s.data(), k)), whole) << k;
  }
}

// Bit-at-a-time definition of the same CRC, to check the table-driven version against.
uint32_t crc32_bitwise(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
  }
  return ~c;
}

TEST(Crc32, MatchesBitwiseDefinitionForAllLengthsAndAlignments) {
  std::vector<uint8_t> b(300);
  uint32_t x = 12345;
  for (auto& v : b) v = static_cast<uint8_t>((x = x * 1103515245u + 12345u) >> 16);
  for (size_t off = 0; off < 8; ++off) {
    for (size_t n = 0; n + off <= b.size(); n += 7) {
      EXPECT_EQ(crc32(b.data() + off, n), crc32_bitwise(b.data() + off, n)) << off << " " << n;
    }
  }
}

}  // namespace mpar::bag
