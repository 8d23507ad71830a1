// SPDX-License-Identifier: Apache-2.0
#pragma once

// Morton (Z-order) sorting: KD-tree queries issued in spatial order hit the same tree nodes and
// target points back to back (≈ 2× faster NN than in random order on a 180 k-point model).

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace mpar::icp {

inline std::uint64_t spread_bits_3(std::uint64_t v) {
  v &= 0x1FFFFF;  // 21 bits
  v = (v | (v << 32)) & 0x1F00000000FFFFull;
  v = (v | (v << 16)) & 0x1F0000FF0000FFull;
  v = (v | (v << 8)) & 0x100F00F00F00F00Full;
  v = (v | (v << 4)) & 0x10C30C30C30C30C3ull;
  v = (v | (v << 2)) & 0x1249249249249249ull;
  return v;
}

/// Permutation that sorts `points` along a Z-order curve of `cell_m` cells.
inline std::vector<std::uint32_t> spatial_order(const std::vector<Eigen::Vector3f>& points, float cell_m = 0.02F) {
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  if (points.empty()) return order;
  Eigen::Vector3f lo = points.front();
  for (const auto& p : points) lo = lo.cwiseMin(p);
  std::vector<std::uint64_t> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f c = (points[i] - lo) / cell_m;
    const auto cell = [](float v) { return static_cast<std::uint64_t>(std::clamp(v, 0.0F, 2097151.0F)); };
    keys[i] = spread_bits_3(cell(c.x())) | (spread_bits_3(cell(c.y())) << 1) | (spread_bits_3(cell(c.z())) << 2);
  }
  std::sort(order.begin(), order.end(), [&keys](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  return order;
}

}  // namespace mpar::icp
