// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/renderer/mesh.hpp>

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace mpar::bim {

/// R = Rz(yaw) Ry(pitch) Rx(roll) from (roll, pitch, yaw) in degrees (the convention of every
/// `rotation_rpy_deg` key in params/).
Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg);

/// Reads a mesh file with Assimp (glTF/GLB, OBJ+MTL, PLY, STL, and whatever else Assimp reads)
/// into world-space render meshes: one per (node, Assimp mesh), i.e. per material, with
/// p_world = T_world_model * (scale * (T_model_node * p_node)). Mirroring node transforms keep the
/// front faces' winding. uv t = 0 is the texture's top row. The material's diffuse / base colour
/// becomes albedo_rgb, its diffuse / base-colour texture (a file relative to the model, or one
/// embedded in glTF/GLB) texture_bgr. Mesh names: the node's name, plus "/<mesh name or index>"
/// when a node holds several meshes.
/// Throws std::invalid_argument for a bad scale or transform and std::runtime_error naming the
/// file and the rule for a missing file, an OBJ's missing MTL, an Assimp parse error, no triangle
/// at all (only points/lines or nothing), non-finite vertices or uvs, and a missing or
/// undecodable texture.
std::vector<render::Mesh> load_mesh_file(const std::string& path, const Eigen::Isometry3d& T_world_model, double scale);

}  // namespace mpar::bim
