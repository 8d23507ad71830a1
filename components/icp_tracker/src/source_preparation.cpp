// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mpar/icp_tracker/icp_registration.hpp>
#include <random>
#include <unordered_map>
#include <utility>

namespace mpar::icp {
namespace {

// Open-addressing voxel table: a std::unordered_map costs several times more per point, and this
// runs on every pixel of every depth frame.
class VoxelTable {
 public:
  struct Slot {
    std::uint64_t key = 0;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    std::uint32_t count = 0;
  };

  /// `storage` is reused across calls (no page faults per frame); it is cleared here.
  VoxelTable(std::size_t expected, std::vector<Slot>& storage) : slots_(storage) {
    std::size_t cap = 1024;
    while (cap < 2 * expected) cap <<= 1;
    slots_.assign(cap, Slot{});
    mask_ = cap - 1;
  }

  void add(std::uint64_t key, const Eigen::Vector3f& p) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    Slot& s = find(key);
    if (s.count == 0) {
      s.key = key;
      ++used_;
    }
    s.sum += p;
    ++s.count;
  }

  template <typename Fn>
  void for_each(Fn&& fn) const {
    for (const Slot& s : slots_)
      if (s.count > 0) fn(s.sum / static_cast<float>(s.count));
  }

  std::size_t size() const { return used_; }
  Eigen::Vector3f centroid(std::uint64_t key) {
    const Slot& s = find(key);
    return s.count > 0 ? Eigen::Vector3f(s.sum / static_cast<float>(s.count)) : Eigen::Vector3f::Zero();
  }

 private:
  static std::size_t hash(std::uint64_t key) { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20); }

  Slot& find(std::uint64_t key) {
    std::size_t i = hash(key) & mask_;
    while (slots_[i].count != 0 && slots_[i].key != key) i = (i + 1) & mask_;
    return slots_[i];
  }

  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(old.size() * 2, Slot{});
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.count == 0) continue;
      Slot& d = find(s.key);
      d = s;
    }
  }

  std::vector<Slot>& slots_;
  std::size_t mask_ = 0;
  std::size_t used_ = 0;
};

std::uint64_t voxel_key(const Eigen::Vector3f& p, float inv_leaf) {
  // 21 bits per axis around 0: ±2^20 voxels (±20 km at 2 cm) — far beyond any depth range.
  const auto cell = [inv_leaf](float v) {
    const auto c = static_cast<std::int64_t>(std::floor(v * inv_leaf)) + (1 << 20);
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(c, 0, (1 << 21) - 1));
  };
  return cell(p.x()) | (cell(p.y()) << 21) | (cell(p.z()) << 42);
}

}  // namespace

std::vector<Eigen::Vector3f> prepare_source(const std::vector<Eigen::Vector3f>& points, double voxel_leaf_m,
                                            int max_points, double min_range_m, std::uint32_t seed,
                                            int max_input_points) {
  const float min_range_sq = static_cast<float>(min_range_m * min_range_m);
  // A regular stride over the (usually organized) input: a lattice of pixels, no RNG per point.
  std::size_t stride = 1;
  if (max_input_points > 0 && points.size() > static_cast<std::size_t>(max_input_points))
    stride =
        (points.size() + static_cast<std::size_t>(max_input_points) - 1) / static_cast<std::size_t>(max_input_points);
  std::vector<Eigen::Vector3f> out;
  if (voxel_leaf_m > 0.0) {
    const float inv_leaf = static_cast<float>(1.0 / voxel_leaf_m);
    thread_local std::vector<VoxelTable::Slot> storage;
    VoxelTable table(std::min<std::size_t>(points.size() / stride / 4, 1u << 14), storage);
    for (std::size_t i = 0; i < points.size(); i += stride) {
      const Eigen::Vector3f& p = points[i];
      if (!p.allFinite() || p.squaredNorm() < min_range_sq) continue;
      table.add(voxel_key(p, inv_leaf), p);
    }
    out.reserve(table.size());
    table.for_each([&out](const Eigen::Vector3f& c) { out.push_back(c); });
  } else {
    out.reserve(points.size() / stride + 1);
    for (std::size_t i = 0; i < points.size(); i += stride) {
      const Eigen::Vector3f& p = points[i];
      if (p.allFinite() && p.squaredNorm() >= min_range_sq) out.push_back(p);
    }
  }
  if (max_points > 0 && out.size() > static_cast<std::size_t>(max_points)) {
    // Partial Fisher–Yates: a uniform subset, identical for identical input and seed.
    std::mt19937 rng(seed);
    const std::size_t k = static_cast<std::size_t>(max_points);
    for (std::size_t i = 0; i < k; ++i) {
      std::uniform_int_distribution<std::size_t> pick(i, out.size() - 1);
      std::swap(out[i], out[pick(rng)]);
    }
    out.resize(k);
  }
  return out;
}

std::vector<std::uint32_t> thin_target(const std::vector<Eigen::Vector3f>& points, double voxel_leaf_m) {
  std::vector<std::uint32_t> keep;
  if (!(voxel_leaf_m > 0.0)) {
    keep.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) keep[i] = static_cast<std::uint32_t>(i);
    return keep;
  }
  const float inv_leaf = static_cast<float>(1.0 / voxel_leaf_m);
  std::vector<VoxelTable::Slot> storage;
  VoxelTable table(points.size() / 4, storage);
  std::vector<std::uint64_t> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    keys[i] = voxel_key(points[i], inv_leaf);
    table.add(keys[i], points[i]);
  }
  // Per voxel the sample closest to the voxel's centroid: a real surface point with its normal.
  std::unordered_map<std::uint64_t, std::pair<float, std::uint32_t>> best;
  best.reserve(table.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float d = (points[i] - table.centroid(keys[i])).squaredNorm();
    auto [it, inserted] = best.try_emplace(keys[i], d, static_cast<std::uint32_t>(i));
    if (!inserted && d < it->second.first) it->second = {d, static_cast<std::uint32_t>(i)};
  }
  keep.reserve(best.size());
  for (const auto& kv : best) keep.push_back(kv.second.second);
  std::sort(keep.begin(), keep.end());
  return keep;
}

}  // namespace mpar::icp
