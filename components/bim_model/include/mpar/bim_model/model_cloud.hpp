// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/bim_model/bim_model.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace mpar::bim {

/// Surface samples of a model in `world`; normals are unit and follow the triangles' winding
/// (counter-clockwise front, the OBJ/glTF/PLY/STL convention).
struct ModelCloud {
  std::vector<Eigen::Vector3f> points_m;
  std::vector<Eigen::Vector3f> normals;
};

/// Even, area-uniform samples at about one point per spacing_m²: each connected coplanar patch of
/// a mesh gets a square lattice of pitch spacing_m (along its first edge, random offset) with one
/// random point per cell (stratified), kept where it falls on a triangle. The expected count is
/// exactly area / spacing_m², and since every cell holds at most one point there are neither
/// clusters nor holes wider than two cells (random per-triangle sampling has both), so
/// registration sees an even density as a depth camera gives. Coplanar neighbours share a lattice,
/// so shared edges are not sampled twice. Deterministic for (meshes, spacing, seed).
/// Throws std::invalid_argument for a spacing outside (0.5 mm, 0.5 m] or more than 5e7 points.
ModelCloud sample_model_cloud(const BimModel& model, double spacing_m, std::uint32_t seed);
ModelCloud sample_mesh_cloud(const std::vector<render::Mesh>& meshes, double spacing_m, std::uint32_t seed);

/// Total triangle area of the meshes in m².
double surface_area_m2(const std::vector<render::Mesh>& meshes);

}  // namespace mpar::bim
