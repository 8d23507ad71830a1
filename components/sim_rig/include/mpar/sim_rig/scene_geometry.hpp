// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/renderer/camera_model.hpp>
#include <mpar/renderer/mesh.hpp>
#include <mpar/sim_rig/scene.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace mpar::sim_rig {

/// Render meshes of every scene item (tags and checkerboards become textured decals).
/// Throws std::runtime_error if a mesh file cannot be read.
std::vector<render::Mesh> build_scene_meshes(const SceneDescription& scene);

/// Checkerboard texture (CV_8UC3) including its white margin; see CheckerboardItem.
cv::Mat draw_checkerboard(const CheckerboardItem& board);
/// World size of the textured rectangle of a board (squares + margin, rounded to whole texels).
Eigen::Vector2d checkerboard_extent_m(const CheckerboardItem& board);

/// Triangles of a mesh file item in world coordinates (Assimp; vertices are scaled, rotated by
/// rotation_rpy_deg, then translated). Throws std::runtime_error if the file cannot be read.
render::Mesh load_mesh_file(const MeshItem& item);

struct RayHit {
  double distance_m = 0.0;  ///< along the (unit) ray direction
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  std::string surface;  ///< name of the item that was hit
};

/// Exact ray casting against the scene's analytic primitives (rectangles, boxes, cylinders) and
/// the triangles of mesh files. Decals lie on their hosts, so hitting either gives the same point.
class RayCaster {
 public:
  /// Throws std::runtime_error if a mesh file cannot be read.
  explicit RayCaster(const SceneDescription& scene);
  ~RayCaster();
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;

  /// Nearest hit with distance in (min_distance_m, max_distance_m], or nullopt.
  std::optional<RayHit> cast(const Eigen::Vector3d& origin_world, const Eigen::Vector3d& direction_world,
                             double min_distance_m = 1e-9,
                             double max_distance_m = std::numeric_limits<double>::infinity()) const;

 private:
  struct Primitives;
  std::unique_ptr<Primitives> primitives_;
};

/// Ground truth of projection: where projector pixel `uv` (OpenCV convention) lands in `world`
/// for a projector with true intrinsics `K_p` and pose `T_world_projector`; nullopt if the ray
/// hits nothing.
std::optional<Eigen::Vector3d> projector_pixel_to_world(const RayCaster& caster, const render::PinholeIntrinsics& K_p,
                                                        const Eigen::Isometry3d& T_world_projector,
                                                        const Eigen::Vector2d& uv);

}  // namespace mpar::sim_rig
