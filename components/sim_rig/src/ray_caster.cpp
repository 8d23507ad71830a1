// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene_geometry.hpp>
#include <mpar/sim_rig/tag_family.hpp>

#include <cmath>

namespace mpar::sim_rig {

struct RayCaster::Primitives {
  struct Rectangle {
    std::string name;
    Eigen::Vector3d centre, x, y, normal;
    Eigen::Vector2d half;
  };
  struct Box {
    std::string name;
    Eigen::Vector3d centre;
    Eigen::Matrix3d R;  // columns: box axes in world
    Eigen::Vector3d half;
  };
  struct Cylinder {
    std::string name;
    Eigen::Vector3d base, axis;
    double radius, height;
  };
  struct Triangles {
    std::string name;
    std::vector<Eigen::Vector3d> v;  // 3 per triangle
    Eigen::AlignedBox3d bounds;
  };
  std::vector<Rectangle> rectangles;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Triangles> meshes;
};

namespace {

struct Best {
  double t;
  const std::string* name = nullptr;
  void offer(double candidate, double t_min, const std::string& n) {
    if (candidate > t_min && candidate <= t) {
      t = candidate;
      name = &n;
    }
  }
};

// Slab test; returns entry/exit distances.
bool slab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
          double& t0, double& t1) {
  t0 = -std::numeric_limits<double>::infinity();
  t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d(i)) < 1e-15) {
      if (o(i) < lo(i) || o(i) > hi(i)) return false;
      continue;
    }
    double a = (lo(i) - o(i)) / d(i);
    double b = (hi(i) - o(i)) / d(i);
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1;
}

}  // namespace

RayCaster::RayCaster(const SceneDescription& scene) : primitives_(std::make_unique<Primitives>()) {
  Primitives& p = *primitives_;
  auto rect = [&](const std::string& name, const Eigen::Vector3d& c, const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                  const Eigen::Vector2d& size) {
    p.rectangles.push_back({name, c, x, y, x.cross(y).normalized(), 0.5 * size});
  };
  for (const PlaneItem& pl : scene.planes) rect(pl.name, pl.centre_m, pl.x_axis, pl.y_axis, pl.size_m);
  if (!scene.tags.items.empty()) {
    const TagFamilyInfo info = tag_family_info(scene.tags.family);
    for (const TagItem& t : scene.tags.items) {
      const double quad = t.size_m * info.total_width / info.width_at_border;
      rect(scene.tags.family + ":" + std::to_string(t.id), t.centre_m, t.x_axis, t.y_axis, {quad, quad});
    }
  }
  for (const CheckerboardItem& b : scene.checkerboards)
    rect(b.name, b.centre_m, b.x_axis, b.y_axis, checkerboard_extent_m(b));
  for (const BoxItem& b : scene.boxes)
    p.boxes.push_back({b.name, b.centre_m, rotation_from_rpy_deg(b.rotation_rpy_deg), 0.5 * b.size_m});
  for (const CylinderItem& c : scene.cylinders)
    p.cylinders.push_back({c.name, c.base_centre_m, c.axis.normalized(), c.radius_m, c.height_m});
  for (const MeshItem& item : scene.meshes) {
    const render::Mesh mesh = load_mesh_file(item);
    Primitives::Triangles tri;
    tri.name = item.name;
    for (std::uint32_t i : mesh.indices) {
      tri.v.push_back(mesh.positions_m[i].cast<double>());
      tri.bounds.extend(tri.v.back());
    }
    p.meshes.push_back(std::move(tri));
  }
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

std::optional<RayHit> RayCaster::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& direction, double t_min,
                                      double t_max) const {
  const Eigen::Vector3d d = direction.normalized();
  Best best{t_max};
  const Primitives& p = *primitives_;
  for (const auto& r : p.rectangles) {
    const double denom = d.dot(r.normal);
    if (std::abs(denom) < 1e-15) continue;
    const double t = (r.centre - o).dot(r.normal) / denom;
    const Eigen::Vector3d q = o + t * d - r.centre;
    if (std::abs(q.dot(r.x)) <= r.half.x() && std::abs(q.dot(r.y)) <= r.half.y()) best.offer(t, t_min, r.name);
  }
  for (const auto& b : p.boxes) {
    const Eigen::Vector3d ol = b.R.transpose() * (o - b.centre);
    const Eigen::Vector3d dl = b.R.transpose() * d;
    double t0 = 0.0, t1 = 0.0;
    if (!slab(ol, dl, -b.half, b.half, t0, t1)) continue;
    best.offer(t0 > t_min ? t0 : t1, t_min, b.name);
  }
  for (const auto& c : p.cylinders) {
    const Eigen::Vector3d w = o - c.base;
    const double oz = w.dot(c.axis);
    const double dz = d.dot(c.axis);
    const Eigen::Vector3d wr = w - oz * c.axis;
    const Eigen::Vector3d dr = d - dz * c.axis;
    const double a = dr.squaredNorm();
    if (a > 1e-18) {
      const double bq = 2.0 * wr.dot(dr);
      const double cq = wr.squaredNorm() - c.radius * c.radius;
      const double disc = bq * bq - 4.0 * a * cq;
      if (disc >= 0.0) {
        const double s = std::sqrt(disc);
        for (double t : {(-bq - s) / (2.0 * a), (-bq + s) / (2.0 * a)}) {
          const double z = oz + t * dz;
          if (z >= 0.0 && z <= c.height) best.offer(t, t_min, c.name);
        }
      }
    }
    if (std::abs(dz) > 1e-15) {
      for (double cap : {0.0, c.height}) {
        const double t = (cap - oz) / dz;
        if ((wr + t * dr).squaredNorm() <= c.radius * c.radius) best.offer(t, t_min, c.name);
      }
    }
  }
  for (const auto& m : p.meshes) {
    double t0 = 0.0, t1 = 0.0;
    if (!slab(o, d, m.bounds.min(), m.bounds.max(), t0, t1) || t1 < t_min || t0 > best.t) continue;
    for (std::size_t i = 0; i + 2 < m.v.size(); i += 3) {
      // Möller–Trumbore.
      const Eigen::Vector3d e1 = m.v[i + 1] - m.v[i];
      const Eigen::Vector3d e2 = m.v[i + 2] - m.v[i];
      const Eigen::Vector3d pv = d.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) < 1e-18) continue;
      const Eigen::Vector3d tv = o - m.v[i];
      const double u = tv.dot(pv) / det;
      if (u < 0.0 || u > 1.0) continue;
      const Eigen::Vector3d qv = tv.cross(e1);
      const double v = d.dot(qv) / det;
      if (v < 0.0 || u + v > 1.0) continue;
      best.offer(e2.dot(qv) / det, t_min, m.name);
    }
  }
  if (best.name == nullptr) return std::nullopt;
  return RayHit{best.t, o + best.t * d, *best.name};
}

std::optional<Eigen::Vector3d> projector_pixel_to_world(const RayCaster& caster, const render::PinholeIntrinsics& K_p,
                                                        const Eigen::Isometry3d& T_world_projector,
                                                        const Eigen::Vector2d& uv) {
  const Eigen::Vector3d direction = T_world_projector.linear() * render::pixel_ray(K_p, uv);
  const auto hit = caster.cast(T_world_projector.translation(), direction);
  if (!hit) return std::nullopt;
  return hit->point_world;
}

}  // namespace mpar::sim_rig
