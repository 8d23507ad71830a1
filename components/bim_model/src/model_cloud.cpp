// SPDX-License-Identifier: Apache-2.0
#include <mpar/bim_model/model_cloud.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace mpar::bim {
namespace {

constexpr double kMaxPoints = 5e7;
constexpr double kMinTriangleArea_m2 = 1e-14;
// Triangles sharing an edge join one lattice when their normals agree to ~0.05° and the far
// vertex lies on the neighbour's plane within this distance.
constexpr double kCoplanarCos = 1.0 - 4e-7;
constexpr double kCoplanarDistance_m = 1e-6;
constexpr double kLatticeCos = 0.9998;  // 1.1°: density error below 0.02 %

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

double unit_of(std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

struct Triangle {
  Eigen::Vector3d v[3];
  Eigen::Vector3d normal;  // unit, from the winding
  double area_m2 = 0.0;
};

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  // The smaller index stays the root, so patch identity does not depend on visiting order.
  void join(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
  }

 private:
  std::vector<std::size_t> parent_;
};

std::vector<Triangle> triangles_of(const render::Mesh& mesh, std::vector<std::array<std::uint32_t, 3>>& corners) {
  std::vector<Triangle> out;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    Triangle tri;
    for (int k = 0; k < 3; ++k) tri.v[k] = mesh.positions_m.at(mesh.indices[t + k]).cast<double>();
    const Eigen::Vector3d n = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]);
    tri.area_m2 = 0.5 * n.norm();
    if (!(tri.area_m2 > kMinTriangleArea_m2)) continue;
    tri.normal = n.normalized();
    out.push_back(tri);
    corners.push_back({mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]});
  }
  return out;
}

// Connected coplanar patches (through shared vertex indices) → the root triangle of each.
std::vector<std::size_t> patches_of(const std::vector<Triangle>& tris,
                                    const std::vector<std::array<std::uint32_t, 3>>& corners) {
  DisjointSets sets(tris.size());
  std::unordered_map<std::uint64_t, std::size_t> edge_owner;
  edge_owner.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = corners[t][k];
      const std::uint32_t b = corners[t][(k + 1) % 3];
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      const auto [it, fresh] = edge_owner.emplace(key, t);
      if (fresh) continue;
      const Triangle& o = tris[it->second];
      const Eigen::Vector3d& far = tris[t].v[(k + 2) % 3];
      if (o.normal.dot(tris[t].normal) > kCoplanarCos && std::abs(o.normal.dot(far - o.v[0])) < kCoplanarDistance_m) {
        sets.join(t, it->second);
      }
    }
  }
  std::vector<std::size_t> root(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) root[t] = sets.find(t);
  return root;
}

struct Lattice {
  Eigen::Vector3d origin, u, w;           // in-plane orthonormal axes
  double offset_u = 0.0, offset_w = 0.0;  // in cells, [0, 1)
  std::uint64_t key = 0;
};

void sample_triangle(const Triangle& tri, const Lattice& lat, double s, ModelCloud& out) {
  Eigen::Vector2d q[3];
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d d = tri.v[k] - lat.origin;
    q[k] = Eigen::Vector2d(d.dot(lat.u), d.dot(lat.w)) / s;  // in cells
  }
  const Eigen::Vector2d lo = q[0].cwiseMin(q[1]).cwiseMin(q[2]);
  const Eigen::Vector2d hi = q[0].cwiseMax(q[1]).cwiseMax(q[2]);
  const double det = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
  if (det == 0.0) return;
  const auto i0 = static_cast<long long>(std::floor(lo.x() - lat.offset_u));
  const auto i1 = static_cast<long long>(std::floor(hi.x() - lat.offset_u));
  const auto j0 = static_cast<long long>(std::floor(lo.y() - lat.offset_w));
  const auto j1 = static_cast<long long>(std::floor(hi.y() - lat.offset_w));
  const Eigen::Vector3f normal = tri.normal.cast<float>();
  for (long long i = i0; i <= i1; ++i) {
    for (long long j = j0; j <= j1; ++j) {
      // The jitter is a function of (patch, cell) only: coplanar neighbours share each cell's point.
      const std::uint64_t h =
          mix(lat.key ^ mix(static_cast<std::uint64_t>(i) * 0xD6E8FEB86659FD93ULL ^ static_cast<std::uint64_t>(j)));
      const Eigen::Vector2d c(static_cast<double>(i) + lat.offset_u + unit_of(h),
                              static_cast<double>(j) + lat.offset_w + unit_of(mix(h)));
      const Eigen::Vector2d e1 = q[1] - q[0], e2 = q[2] - q[0], d = c - q[0];
      const double b1 = (d.x() * e2.y() - d.y() * e2.x()) / det;
      const double b2 = (e1.x() * d.y() - e1.y() * d.x()) / det;
      const double b0 = 1.0 - b1 - b2;
      if (b0 < 0.0 || b1 < 0.0 || b2 < 0.0) continue;
      out.points_m.push_back((b0 * tri.v[0] + b1 * tri.v[1] + b2 * tri.v[2]).cast<float>());
      out.normals.push_back(normal);
    }
  }
}

}  // namespace

double surface_area_m2(const std::vector<render::Mesh>& meshes) {
  double area = 0.0;
  for (const render::Mesh& m : meshes) {
    std::vector<std::array<std::uint32_t, 3>> corners;
    for (const Triangle& t : triangles_of(m, corners)) area += t.area_m2;
  }
  return area;
}

ModelCloud sample_mesh_cloud(const std::vector<render::Mesh>& meshes, double spacing_m, std::uint32_t seed) {
  if (!(spacing_m > 5e-4 && spacing_m <= 0.5)) {
    throw std::invalid_argument("sample_model_cloud: spacing_m must be in (0.0005, 0.5] m (got " +
                                std::to_string(spacing_m) + ")");
  }
  const double expected = surface_area_m2(meshes) / (spacing_m * spacing_m);
  if (expected > kMaxPoints) {
    throw std::invalid_argument("sample_model_cloud: " + std::to_string(expected) + " points at spacing " +
                                std::to_string(spacing_m) + " m exceed the limit of 5e7; use a larger spacing");
  }
  ModelCloud out;
  out.points_m.reserve(static_cast<std::size_t>(expected * 1.05) + 16);
  out.normals.reserve(out.points_m.capacity());
  for (std::size_t mi = 0; mi < meshes.size(); ++mi) {
    std::vector<std::array<std::uint32_t, 3>> corners;
    const std::vector<Triangle> tris = triangles_of(meshes[mi], corners);
    const std::vector<std::size_t> root = patches_of(tris, corners);
    std::unordered_map<std::size_t, Lattice> lattices;
    for (std::size_t t = 0; t < tris.size(); ++t) {
      // A finely tessellated curved surface can chain into one "patch" through nearly coplanar
      // neighbours; triangles tilted away from the patch's lattice plane get their own lattice so
      // the projected cell area (and so the density) stays right.
      const std::size_t owner = tris[t].normal.dot(tris[root[t]].normal) > kLatticeCos ? root[t] : t;
      auto it = lattices.find(owner);
      if (it == lattices.end()) {
        const Triangle& r = tris[owner];
        Lattice lat;
        lat.key = mix(mix(seed) ^ mix((static_cast<std::uint64_t>(mi) << 32) ^ owner));
        lat.origin = r.v[0];
        lat.u = (r.v[1] - r.v[0]).normalized();
        lat.w = r.normal.cross(lat.u);
        lat.offset_u = unit_of(mix(lat.key + 1));
        lat.offset_w = unit_of(mix(lat.key + 2));
        it = lattices.emplace(owner, lat).first;
      }
      sample_triangle(tris[t], it->second, spacing_m, out);
    }
  }
  return out;
}

ModelCloud sample_model_cloud(const BimModel& model, double spacing_m, std::uint32_t seed) {
  return sample_mesh_cloud(model.meshes, spacing_m, seed);
}

}  // namespace mpar::bim
