// SPDX-License-Identifier: Apache-2.0
#include <mpar/bim_model/surface_query.hpp>

#include <limits>

namespace mpar::bim {

// Region test over the triangle's Voronoi regions (vertices, edges, face).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (denom == 0.0) return a;  // degenerate triangle
  return a + ab * (vb / denom) + ac * (vc / denom);
}

std::optional<SurfacePoint> closest_surface_point(const BimModel& model, const Eigen::Vector3d& p_world,
                                                  const std::string& surface) {
  std::optional<SurfacePoint> best;
  for (const render::Mesh& m : model.meshes) {
    if (!surface.empty() && m.name != surface) continue;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const Eigen::Vector3d q = closest_point_on_triangle(p_world, m.positions_m[m.indices[t]].cast<double>(),
                                                          m.positions_m[m.indices[t + 1]].cast<double>(),
                                                          m.positions_m[m.indices[t + 2]].cast<double>());
      const double d = (q - p_world).norm();
      if (!best || d < best->distance_m) best = SurfacePoint{q, d, m.name};
    }
    if (!best && !surface.empty()) best = SurfacePoint{p_world, std::numeric_limits<double>::infinity(), m.name};
  }
  return best;
}

}  // namespace mpar::bim
