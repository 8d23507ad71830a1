// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace mpar::planar_pose {

/// One printed tag: corners in `world`, apriltag order (bottom-left, bottom-right, top-right,
/// top-left as seen from the front of the tag).
struct TagMapEntry {
  int id = -1;
  double size_m = 0.0;  ///< edge of the black border square
  std::array<Eigen::Vector3d, 4> corners_world_m;
};

/// A planar board of tags. The board frame has the plane as z = 0 and z out of the tag faces;
/// for a board in the world plane z = 0 facing +z, T_world_board is the identity.
struct TagMap {
  std::string name;
  std::string family = "tag36h11";
  std::string frame_id = "world";
  std::vector<TagMapEntry> tags;
  Eigen::Isometry3d T_world_board = Eigen::Isometry3d::Identity();
  /// Corners of tags[i] in board coordinates (x, y) — the paper's X~_w with Z = 0.
  std::vector<std::array<Eigen::Vector2d, 4>> corners_board_m;

  /// Index into `tags`, or -1.
  int index_of(int id) const;
};

/// Corners of a tag centred at the origin of its own frame (x right, y up, z out of the face).
std::array<Eigen::Vector3d, 4> tag_corners_in_tag_frame(double size_m);

/// Validates the tags (ids >= 0 and unique, sizes > 0, corners forming a square of that size,
/// all faces on one plane within `planarity_tolerance_m` and facing the same way) and derives the
/// board frame. Throws std::invalid_argument with every violation, prefixed by `source`.
TagMap make_tag_map(std::string name, std::string family, std::vector<TagMapEntry> tags,
                    const std::string& source = "tag map", double planarity_tolerance_m = 5e-4);

/// Loads
///   tag_map:
///     name: wall_poster
///     family: tag36h11
///     frame_id: world
///     planarity_tolerance_m: 0.0005      # optional
///     tags:
///       - {id: 0, size_m: 0.10, position_m: [x, y, z], orientation_xyzw: [0, 0, 0, 1]}
///       - {id: 1, size_m: 0.10, corners_m: [[x,y,z], [x,y,z], [x,y,z], [x,y,z]]}
/// `position_m`/`orientation_xyzw` give the tag frame in world (x right, y up, z out of the face);
/// `corners_m` gives the four corners directly (apriltag order). Exactly one form per tag.
TagMap load_tag_map(const std::string& path);
TagMap parse_tag_map(const std::string& yaml_text, const std::string& source);

}  // namespace mpar::planar_pose
