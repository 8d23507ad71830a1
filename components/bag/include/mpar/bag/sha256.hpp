// SPDX-License-Identifier: Apache-2.0
#pragma once
// SHA-256 (FIPS 180-4), for the RIHS01 type hashes rosbag2 stores per topic. Our own so that the
// bag library needs no crypto dependency; speed does not matter here (a few hundred bytes a type).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mpar::bag {

/// Digest of `size` bytes at `data`.
std::array<uint8_t, 32> sha256(const void* data, size_t size);

/// Lower-case hex digest of `text` (64 characters), as Python's hashlib hexdigest() prints it.
std::string sha256_hex(std::string_view text);

}  // namespace mpar::bag
