// SPDX-License-Identifier: Apache-2.0
#pragma once
// Synthetic sensor payloads for the recording benchmarks (mpar_bag_bench, mpar_record_bench):
// a 1280x720 bgr8 image and a 640x576 xyz float32 cloud that compress like a real sensor
// stream (smooth structure plus a few levels of noise, fixed seeds), in `variant` flavours so
// that consecutive frames differ.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace mpar::bag::bench {

constexpr int kImageWidth = 1280, kImageHeight = 720;
constexpr int kCloudWidth = 640, kCloudHeight = 576;

struct Lcg {
  uint32_t s;
  uint32_t next() { return s = s * 1664525u + 1013904223u; }
};

/// kImageWidth x kImageHeight x 3 bytes: a shaded wall with dark squares, +-4 grey levels of noise.
inline std::vector<uint8_t> synthetic_bgr8(int variant) {
  std::vector<uint8_t> px(static_cast<size_t>(kImageWidth) * kImageHeight * 3);
  Lcg rng{static_cast<uint32_t>(1234 + variant)};
  for (int y = 0; y < kImageHeight; ++y) {
    for (int x = 0; x < kImageWidth; ++x) {
      const int wall = 120 + static_cast<int>(40.0 * std::sin((x + 7 * variant) * 0.01) * std::cos(y * 0.013));
      const bool tag = ((x / 40 + y / 40 + variant) % 9 == 0);
      const int noise = static_cast<int>(rng.next() >> 29) - 4;  // -4..3
      const int v = tag ? 20 + noise : wall + noise;
      for (int c = 0; c < 3; ++c) {
        px[static_cast<size_t>((y * kImageWidth + x) * 3 + c)] =
            static_cast<uint8_t>(std::min(255, std::max(0, v + 10 * c)));
      }
    }
  }
  return px;
}

/// kCloudWidth x kCloudHeight points of 3 float32: a wall 2 m away with a corner, depth quantised to
/// 1 mm like a ToF sensor, +-2 mm noise.
inline std::vector<uint8_t> synthetic_xyz(int variant) {
  std::vector<uint8_t> data(static_cast<size_t>(kCloudWidth) * kCloudHeight * 12);
  Lcg rng{static_cast<uint32_t>(99 + variant)};
  for (int v = 0; v < kCloudHeight; ++v) {
    for (int u = 0; u < kCloudWidth; ++u) {
      const double z_m = std::round((2.0 + 0.4 * std::fabs(u - 320 - variant) / 320.0) * 1000.0 +
                                    static_cast<int>(rng.next() >> 30) - 2) /
                         1000.0;
      const float xyz[3] = {static_cast<float>((u - 320) / 504.0 * z_m), static_cast<float>((v - 288) / 504.0 * z_m),
                            static_cast<float>(z_m)};
      std::memcpy(&data[static_cast<size_t>((v * kCloudWidth + u) * 12)], xyz, 12);
    }
  }
  return data;
}

}  // namespace mpar::bag::bench
