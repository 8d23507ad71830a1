// SPDX-License-Identifier: Apache-2.0
#include "mpar/planar_pose/tag_map.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include <Eigen/SVD>

#include "mpar/planar_pose/yaml_reader.hpp"

namespace mpar::planar_pose {

int TagMap::index_of(int id) const {
  for (std::size_t i = 0; i < tags.size(); ++i) {
    if (tags[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::array<Eigen::Vector3d, 4> tag_corners_in_tag_frame(double size_m) {
  const double h = size_m / 2.0;
  return {Eigen::Vector3d(-h, -h, 0), Eigen::Vector3d(h, -h, 0), Eigen::Vector3d(h, h, 0), Eigen::Vector3d(-h, h, 0)};
}

namespace {

constexpr double kSquareTolerance = 1e-4;  // relative to the tag size

std::string tag_key(std::size_t index, int id) {
  return "tags[" + std::to_string(index) + "] (id " + std::to_string(id) + ")";
}

// Checks one tag's corners form a square with edge size_m; returns its face normal.
bool check_square(const TagMapEntry& tag, std::size_t index, std::vector<std::string>& errors,
                  Eigen::Vector3d& normal) {
  const auto& c = tag.corners_world_m;
  for (const auto& p : c) {
    if (!p.allFinite()) {
      errors.push_back(tag_key(index, tag.id) + ".corners: must be finite");
      return false;
    }
  }
  const double tol = kSquareTolerance * tag.size_m + 1e-9;
  for (int k = 0; k < 4; ++k) {
    const double edge = (c[(k + 1) % 4] - c[k]).norm();
    if (std::abs(edge - tag.size_m) > tol) {
      std::ostringstream msg;
      msg << tag_key(index, tag.id) << ".corners: edge " << k << " is " << edge << " m, size_m is " << tag.size_m
          << " (degenerate or not a square)";
      errors.push_back(msg.str());
      return false;
    }
  }
  const double diag = std::sqrt(2.0) * tag.size_m;
  if (std::abs((c[2] - c[0]).norm() - diag) > 2 * tol || std::abs((c[3] - c[1]).norm() - diag) > 2 * tol) {
    errors.push_back(tag_key(index, tag.id) + ".corners: diagonals do not match a square (degenerate board)");
    return false;
  }
  normal = (c[1] - c[0]).cross(c[2] - c[1]).normalized();
  return true;
}

}  // namespace

TagMap make_tag_map(std::string name, std::string family, std::vector<TagMapEntry> tags, const std::string& source,
                    double planarity_tolerance_m) {
  std::vector<std::string> errors;
  if (tags.empty()) errors.push_back("tags: must list at least one tag");
  if (family.empty()) errors.push_back("family: must not be empty");
  if (!(planarity_tolerance_m > 0.0) || !std::isfinite(planarity_tolerance_m)) {
    errors.push_back("planarity_tolerance_m: must be > 0");
    planarity_tolerance_m = 5e-4;
  }
  std::map<int, std::size_t> first_index;
  std::vector<Eigen::Vector3d> normals;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const TagMapEntry& tag = tags[i];
    if (tag.id < 0) errors.push_back(tag_key(i, tag.id) + ".id: must be >= 0");
    const auto [it, inserted] = first_index.emplace(tag.id, i);
    if (!inserted) {
      errors.push_back(tag_key(i, tag.id) + ".id: duplicate id " + std::to_string(tag.id) + " (also tags[" +
                       std::to_string(it->second) + "])");
    }
    if (!(tag.size_m > 0.0) || !std::isfinite(tag.size_m)) {
      errors.push_back(tag_key(i, tag.id) + ".size_m: must be finite and > 0");
      continue;
    }
    Eigen::Vector3d normal;
    if (check_square(tag, i, errors, normal)) normals.push_back(normal);
  }

  TagMap map;
  map.name = std::move(name);
  map.family = std::move(family);
  if (errors.empty()) {
    for (std::size_t i = 1; i < normals.size(); ++i) {
      if (normals[i].dot(normals[0]) < 0.999) {
        errors.push_back(tag_key(i, tags[i].id) + ": face normal differs from tags[0] by " +
                         std::to_string(std::acos(std::min(1.0, normals[i].dot(normals[0]))) * 57.29577951308232) +
                         " deg (non-planar board or tag facing the other way)");
      }
    }
  }
  if (errors.empty()) {
    // Least-squares plane through all corners; its normal oriented like the tag faces.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (const auto& tag : tags)
      for (const auto& p : tag.corners_world_m) centroid += p, ++n;
    centroid /= static_cast<double>(n);
    Eigen::MatrixXd centred(3, n);
    std::size_t col = 0;
    for (const auto& tag : tags)
      for (const auto& p : tag.corners_world_m) centred.col(static_cast<Eigen::Index>(col++)) = p - centroid;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullU);
    Eigen::Vector3d z = svd.matrixU().col(2);
    if (z.dot(normals[0]) < 0) z = -z;
    for (std::size_t i = 0; i < tags.size(); ++i) {
      for (const auto& p : tags[i].corners_world_m) {
        const double d = std::abs(z.dot(p - centroid));
        if (d > planarity_tolerance_m) {
          errors.push_back(tag_key(i, tags[i].id) + ": corner " + std::to_string(d) +
                           " m off the board plane (non-planar board, tolerance " +
                           std::to_string(planarity_tolerance_m) + " m)");
          break;
        }
      }
    }
    if (errors.empty()) {
      // Board x: world x projected into the plane (world y if x is nearly normal); origin: the
      // world origin projected into the plane. A board in world z = 0 gets the identity.
      Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
      if (x.norm() < 0.5) x = Eigen::Vector3d::UnitY() - z * z.y();
      x.normalize();
      const Eigen::Vector3d y = z.cross(x);
      map.T_world_board.linear().col(0) = x;
      map.T_world_board.linear().col(1) = y;
      map.T_world_board.linear().col(2) = z;
      map.T_world_board.translation() = z * z.dot(centroid);
      const Eigen::Isometry3d T_board_world = map.T_world_board.inverse();
      for (const auto& tag : tags) {
        std::array<Eigen::Vector2d, 4> board;
        for (int k = 0; k < 4; ++k) board[k] = (T_board_world * tag.corners_world_m[k]).head<2>();
        map.corners_board_m.push_back(board);
      }
    }
  }
  if (!errors.empty()) {
    std::ostringstream out;
    out << source << ": ";
    for (std::size_t i = 0; i < errors.size(); ++i) out << (i ? "; " : "") << errors[i];
    throw std::invalid_argument(out.str());
  }
  map.tags = std::move(tags);
  return map;
}

TagMap parse_tag_map(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = detail::load_yaml_text(yaml_text, source);
  detail::YamlReader reader(source);
  std::string name, family = "tag36h11", frame_id = "world";
  double tolerance = 5e-4;
  std::vector<TagMapEntry> tags;
  if (reader.check_map(root, "", {"tag_map"})) {
    const YAML::Node node = root["tag_map"];
    const std::string path = "tag_map";
    if (!node.IsDefined()) {
      reader.error(path, "required");
    } else if (reader.check_map(node, path, {"name", "family", "frame_id", "planarity_tolerance_m", "tags"})) {
      if (auto v = reader.text(node, path, "name")) name = *v;
      if (auto v = reader.text(node, path, "family", false)) family = *v;
      if (auto v = reader.text(node, path, "frame_id", false)) frame_id = *v;
      if (auto v = reader.number(node, path, "planarity_tolerance_m", false)) tolerance = *v;
      const YAML::Node list = node["tags"];
      if (!list.IsDefined() || !list.IsSequence()) {
        reader.error(path + ".tags", "required sequence of tags");
      } else {
        for (std::size_t i = 0; i < list.size(); ++i) {
          const std::string key = path + ".tags[" + std::to_string(i) + "]";
          const YAML::Node t = list[i];
          if (!reader.check_map(t, key, {"id", "size_m", "position_m", "orientation_xyzw", "corners_m"})) continue;
          TagMapEntry entry;
          const auto id = reader.integer(t, key, "id");
          const auto size = reader.number(t, key, "size_m");
          if (id) entry.id = *id;
          if (size) entry.size_m = *size;
          const bool has_pose = reader.has(t, "position_m") || reader.has(t, "orientation_xyzw");
          const bool has_corners = reader.has(t, "corners_m");
          if (has_pose == has_corners) {
            reader.error(key, "give either position_m + orientation_xyzw or corners_m");
            continue;
          }
          if (has_pose) {
            const auto p = reader.numbers(t, key, "position_m", 3);
            const auto q = reader.numbers(t, key, "orientation_xyzw", 4);
            if (!p || !q || !size) continue;
            const Eigen::Quaterniond quat((*q)[3], (*q)[0], (*q)[1], (*q)[2]);
            if (std::abs(quat.norm() - 1.0) > 1e-3) {
              reader.error(key + ".orientation_xyzw", "must be a unit quaternion");
              continue;
            }
            Eigen::Isometry3d T_world_tag = Eigen::Isometry3d::Identity();
            T_world_tag.linear() = quat.normalized().toRotationMatrix();
            T_world_tag.translation() = Eigen::Vector3d((*p)[0], (*p)[1], (*p)[2]);
            const auto local = tag_corners_in_tag_frame(*size);
            for (int k = 0; k < 4; ++k) entry.corners_world_m[k] = T_world_tag * local[k];
          } else {
            const YAML::Node corners = t["corners_m"];
            if (!corners.IsSequence() || corners.size() != 4) {
              reader.error(key + ".corners_m", "must be a sequence of 4 [x, y, z] points");
              continue;
            }
            bool good = true;
            for (std::size_t k = 0; k < 4; ++k) {
              YAML::Node holder;
              holder["p"] = corners[k];
              const auto p = reader.numbers(holder, key + ".corners_m[" + std::to_string(k) + "]", "p", 3);
              if (!p) {
                good = false;
                continue;
              }
              entry.corners_world_m[k] = Eigen::Vector3d((*p)[0], (*p)[1], (*p)[2]);
            }
            if (!good) continue;
          }
          tags.push_back(entry);
        }
      }
    }
  }
  reader.finish();
  TagMap map = make_tag_map(name, family, std::move(tags), source, tolerance);
  map.frame_id = frame_id;
  return map;
}

TagMap load_tag_map(const std::string& path) { return parse_tag_map(detail::read_text_file(path), path); }

}  // namespace mpar::planar_pose
