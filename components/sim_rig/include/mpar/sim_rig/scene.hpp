// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace mpar::sim_rig {

/// Finite rectangle: centre, unit in-plane axes (x = texture right, y = texture up; the visible
/// front faces along x_axis × y_axis), size along x and y. Albedo is linear RGB in [0, 1].
struct PlaneItem {
  std::string name;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d y_axis = Eigen::Vector3d::UnitY();
  Eigen::Vector2d size_m{1.0, 1.0};
  Eigen::Vector3d albedo_rgb{0.85, 0.85, 0.85};
  int decal_layer = 0;  ///< > 0: printed on a coplanar surface (poster), drawn above lower layers
};

struct BoxItem {
  std::string name;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_rpy_deg = Eigen::Vector3d::Zero();  ///< R = Rz(yaw) Ry(pitch) Rx(roll)
  Eigen::Vector3d size_m{0.1, 0.1, 0.1};
  Eigen::Vector3d albedo_rgb{0.7, 0.7, 0.7};
};

struct CylinderItem {
  std::string name;
  Eigen::Vector3d base_centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius_m = 0.05;
  double height_m = 0.2;
  Eigen::Vector3d albedo_rgb{0.7, 0.7, 0.7};
  int segments = 96;  ///< facets of the rendered mesh (the ray caster uses the exact cylinder)
};

/// A printed tag. size_m is apriltag's tag size: the edge of the black border square
/// (width_at_border cells); the white quiet zone drawn around it is not part of it.
struct TagItem {
  int id = 0;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();  ///< tag image right
  Eigen::Vector3d y_axis = Eigen::Vector3d::UnitY();  ///< tag image up; front faces x × y
  double size_m = 0.08;
};

struct TagSet {
  std::string family = "tag36h11";
  double size_m = 0.08;  ///< default size of items without their own
  int px_per_cell = 24;  ///< texture resolution
  int decal_layer = 2;   ///< tags sit on posters (layer 1) which sit on walls
  std::vector<TagItem> items;
};

/// Checkerboard of squares.x × squares.y squares (inner corners (x-1) × (y-1)); the top-left
/// square (towards -x_axis, +y_axis) is black; a white margin surrounds it.
struct CheckerboardItem {
  std::string name;
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d y_axis = Eigen::Vector3d::UnitY();
  Eigen::Vector2i squares{10, 7};
  double square_size_m = 0.04;
  double margin_m = 0.04;
  int px_per_square = 64;
  int decal_layer = 1;
};

/// Triangle mesh from a file (anything Assimp reads), placed by translation and rotation after a
/// uniform scale. `file` is resolved relative to the scene file's directory.
struct MeshItem {
  std::string name;
  std::string file;
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_rpy_deg = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Vector3d albedo_rgb{0.7, 0.7, 0.7};
};

/// A static scene in `world`, loaded from YAML (see params/scene_*.yaml for the schema).
struct SceneDescription {
  std::string name;
  std::string source_file;  ///< the YAML it came from ("" if built in code)
  std::vector<PlaneItem> planes;
  std::vector<BoxItem> boxes;
  std::vector<CylinderItem> cylinders;
  TagSet tags;
  std::vector<CheckerboardItem> checkerboards;
  std::vector<MeshItem> meshes;

  /// Every violated rule as "key.path: rule" (e.g. "tags.items[3].id: ...").
  std::vector<std::string> violations() const;
};

/// Reads and validates a scene file. Throws std::invalid_argument naming the file, every key
/// that is missing, unknown, mistyped or violates a rule (a mesh file that does not exist, an
/// unknown tag family, a duplicate tag id...).
SceneDescription load_scene(const std::string& file);

/// Four world corners of a tag in apriltag's order: bottom-left, bottom-right, top-right, top-left
/// of the tag's own image (i.e. (-s/2, -s/2), (s/2, -s/2), (s/2, s/2), (-s/2, s/2) along
/// (x_axis, y_axis) around the centre, s = size_m), the order apriltag_detection_t::p reports.
using TagCorners = std::array<Eigen::Vector3d, 4>;
TagCorners tag_world_corners(const TagItem& tag);
/// Tag map of the scene: id → corners (order as above).
std::map<int, TagCorners> tag_map(const SceneDescription& scene);

/// Inner corners of a checkerboard in row-major order, starting at the top-left inner corner,
/// rows advancing along -y_axis, columns along +x_axis.
std::vector<Eigen::Vector3d> checkerboard_inner_corners(const CheckerboardItem& board);

/// R = Rz(yaw) Ry(pitch) Rx(roll) from (roll, pitch, yaw) in degrees.
Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg);

}  // namespace mpar::sim_rig
