// SPDX-License-Identifier: Apache-2.0
#include <mpar/renderer/mesh.hpp>

#include <Eigen/Geometry>
#include <cmath>

namespace mpar::render {
namespace {

void add_quad(Mesh& mesh, const Eigen::Vector3d& top_left, const Eigen::Vector3d& right, const Eigen::Vector3d& down) {
  const auto base = static_cast<std::uint32_t>(mesh.positions_m.size());
  const Eigen::Vector3d corners[4] = {top_left, top_left + right, top_left + right + down, top_left + down};
  const Eigen::Vector2f uvs[4] = {{0.0F, 0.0F}, {1.0F, 0.0F}, {1.0F, 1.0F}, {0.0F, 1.0F}};
  for (int i = 0; i < 4; ++i) {
    mesh.positions_m.push_back(corners[i].cast<float>());
    mesh.uvs.push_back(uvs[i]);
  }
  for (std::uint32_t i : {0U, 1U, 2U, 0U, 2U, 3U}) mesh.indices.push_back(base + i);
}

}  // namespace

Mesh make_rectangle(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& x_axis,
                    const Eigen::Vector3d& y_axis, const Eigen::Vector2d& size_m) {
  Mesh mesh;
  mesh.name = name;
  const Eigen::Vector3d right = x_axis * size_m.x();
  const Eigen::Vector3d up = y_axis * size_m.y();
  add_quad(mesh, centre - 0.5 * right + 0.5 * up, right, -up);
  return mesh;
}

Mesh make_box(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Matrix3d& R_world_box,
              const Eigen::Vector3d& size_m) {
  Mesh mesh;
  mesh.name = name;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d n = R_world_box.col(axis);
    const Eigen::Vector3d a = R_world_box.col((axis + 1) % 3) * size_m((axis + 1) % 3);
    const Eigen::Vector3d b = R_world_box.col((axis + 2) % 3) * size_m((axis + 2) % 3);
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector3d face_centre = centre + side * 0.5 * size_m(axis) * n;
      add_quad(mesh, face_centre - 0.5 * a - 0.5 * b, a, b);
    }
  }
  return mesh;
}

Mesh make_cylinder(const std::string& name, const Eigen::Vector3d& base_centre, const Eigen::Vector3d& axis,
                   double radius_m, double height_m, int segments) {
  Mesh mesh;
  mesh.name = name;
  const Eigen::Vector3d z = axis.normalized();
  const Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = z.cross(helper).normalized();
  const Eigen::Vector3d y = z.cross(x);
  const Eigen::Vector3d top_centre = base_centre + height_m * z;
  auto rim = [&](int i) {
    const double phi = 2.0 * M_PI * static_cast<double>(i) / segments;
    return Eigen::Vector3d(radius_m * (std::cos(phi) * x + std::sin(phi) * y));
  };
  for (int i = 0; i < segments; ++i) {
    const auto base = static_cast<std::uint32_t>(mesh.positions_m.size());
    const float s0 = static_cast<float>(i) / static_cast<float>(segments);
    const float s1 = static_cast<float>(i + 1) / static_cast<float>(segments);
    const Eigen::Vector3d r0 = rim(i);
    const Eigen::Vector3d r1 = rim(i + 1);
    mesh.positions_m.push_back((top_centre + r0).cast<float>());
    mesh.positions_m.push_back((top_centre + r1).cast<float>());
    mesh.positions_m.push_back((base_centre + r1).cast<float>());
    mesh.positions_m.push_back((base_centre + r0).cast<float>());
    mesh.uvs.insert(mesh.uvs.end(), {{s0, 0.0F}, {s1, 0.0F}, {s1, 1.0F}, {s0, 1.0F}});
    for (std::uint32_t k : {0U, 1U, 2U, 0U, 2U, 3U}) mesh.indices.push_back(base + k);
    // Caps as fans of separate triangles (texture is uniform on caps).
    for (const Eigen::Vector3d& c : {top_centre, base_centre}) {
      const auto cap = static_cast<std::uint32_t>(mesh.positions_m.size());
      mesh.positions_m.push_back(c.cast<float>());
      mesh.positions_m.push_back((c + r0).cast<float>());
      mesh.positions_m.push_back((c + r1).cast<float>());
      mesh.uvs.insert(mesh.uvs.end(), {{0.5F, 0.5F}, {0.5F, 0.5F}, {0.5F, 0.5F}});
      for (std::uint32_t k : {0U, 1U, 2U}) mesh.indices.push_back(cap + k);
    }
  }
  return mesh;
}

}  // namespace mpar::render
