// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/tag_family.hpp>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mpar::sim_rig {
namespace {

constexpr double kAxisTolerance = 1e-6;

std::string str(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

void check_axes(std::vector<std::string>& out, const std::string& key, const Eigen::Vector3d& x,
                const Eigen::Vector3d& y) {
  if (std::abs(x.norm() - 1.0) > kAxisTolerance)
    out.push_back(key + ".x_axis: must be a unit vector (got " + str(x) + ")");
  if (std::abs(y.norm() - 1.0) > kAxisTolerance)
    out.push_back(key + ".y_axis: must be a unit vector (got " + str(y) + ")");
  if (std::abs(x.dot(y)) > kAxisTolerance) out.push_back(key + ".y_axis: must be perpendicular to x_axis");
}

void check_albedo(std::vector<std::string>& out, const std::string& key, const Eigen::Vector3d& a) {
  if ((a.array() < 0.0).any() || (a.array() > 1.0).any()) {
    out.push_back(key + ".albedo_rgb: each channel must be in [0, 1] (got " + str(a) + ")");
  }
}

std::string idx(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

}  // namespace

Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d r = rpy_deg * M_PI / 180.0;
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::vector<std::string> SceneDescription::violations() const {
  std::vector<std::string> out;
  if (name.empty()) out.push_back("name: must not be empty");
  if (planes.empty() && boxes.empty() && cylinders.empty() && meshes.empty() && checkerboards.empty()) {
    out.push_back("planes: the scene has no surfaces");
  }
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const PlaneItem& p = planes[i];
    const std::string key = idx("planes", i);
    check_axes(out, key, p.x_axis, p.y_axis);
    if (!(p.size_m.x() > 0.0 && p.size_m.y() > 0.0)) out.push_back(key + ".size_m: both sizes must be > 0");
    check_albedo(out, key, p.albedo_rgb);
    if (p.decal_layer < 0 || p.decal_layer > 8) out.push_back(key + ".decal_layer: must be in [0, 8]");
  }
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string key = idx("boxes", i);
    if (!(boxes[i].size_m.array() > 0.0).all()) out.push_back(key + ".size_m: all sizes must be > 0");
    check_albedo(out, key, boxes[i].albedo_rgb);
  }
  for (std::size_t i = 0; i < cylinders.size(); ++i) {
    const CylinderItem& c = cylinders[i];
    const std::string key = idx("cylinders", i);
    if (std::abs(c.axis.norm() - 1.0) > kAxisTolerance) out.push_back(key + ".axis: must be a unit vector");
    if (!(c.radius_m > 0.0)) out.push_back(key + ".radius_m: must be > 0");
    if (!(c.height_m > 0.0)) out.push_back(key + ".height_m: must be > 0");
    if (c.segments < 8 || c.segments > 1024) out.push_back(key + ".segments: must be in [8, 1024]");
    check_albedo(out, key, c.albedo_rgb);
  }
  bool family_ok = true;
  TagFamilyInfo info;
  try {
    info = tag_family_info(tags.family);
  } catch (const std::invalid_argument& e) {
    family_ok = false;
    if (!tags.items.empty()) out.push_back(std::string("tags.family: ") + e.what());
  }
  if (!(tags.size_m > 0.0)) out.push_back("tags.size_m: must be > 0");
  if (tags.px_per_cell < 2 || tags.px_per_cell > 128) out.push_back("tags.px_per_cell: must be in [2, 128]");
  if (tags.decal_layer < 1 || tags.decal_layer > 8) out.push_back("tags.decal_layer: must be in [1, 8]");
  std::set<int> ids;
  for (std::size_t i = 0; i < tags.items.size(); ++i) {
    const TagItem& t = tags.items[i];
    const std::string key = idx("tags.items", i);
    if (family_ok && (t.id < 0 || t.id >= info.ncodes)) {
      out.push_back(key + ".id: must be in [0, " + std::to_string(info.ncodes - 1) + "] for " + tags.family + " (got " +
                    std::to_string(t.id) + ")");
    }
    if (!ids.insert(t.id).second) out.push_back(key + ".id: duplicate tag id " + std::to_string(t.id));
    if (!(t.size_m > 0.0)) out.push_back(key + ".size_m: must be > 0");
    check_axes(out, key, t.x_axis, t.y_axis);
  }
  for (std::size_t i = 0; i < checkerboards.size(); ++i) {
    const CheckerboardItem& b = checkerboards[i];
    const std::string key = idx("checkerboards", i);
    check_axes(out, key, b.x_axis, b.y_axis);
    if (b.squares.x() < 2 || b.squares.y() < 2) out.push_back(key + ".squares_x/squares_y: must be >= 2");
    if (!(b.square_size_m > 0.0)) out.push_back(key + ".square_size_m: must be > 0");
    if (!(b.margin_m >= 0.0)) out.push_back(key + ".margin_m: must be >= 0");
    if (b.px_per_square < 4 || b.px_per_square > 512) out.push_back(key + ".px_per_square: must be in [4, 512]");
    if (b.decal_layer < 0 || b.decal_layer > 8) out.push_back(key + ".decal_layer: must be in [0, 8]");
  }
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const MeshItem& m = meshes[i];
    const std::string key = idx("meshes", i);
    if (m.file.empty()) {
      out.push_back(key + ".file: must not be empty");
    } else if (!std::filesystem::is_regular_file(m.file)) {
      out.push_back(key + ".file: mesh file does not exist: " + m.file);
    }
    if (!(m.scale > 0.0)) out.push_back(key + ".scale: must be > 0");
    check_albedo(out, key, m.albedo_rgb);
  }
  return out;
}

TagCorners tag_world_corners(const TagItem& tag) {
  const double h = 0.5 * tag.size_m;
  const Eigen::Vector3d& x = tag.x_axis;
  const Eigen::Vector3d& y = tag.y_axis;
  return {tag.centre_m - h * x - h * y, tag.centre_m + h * x - h * y, tag.centre_m + h * x + h * y,
          tag.centre_m - h * x + h * y};
}

std::map<int, TagCorners> tag_map(const SceneDescription& scene) {
  std::map<int, TagCorners> out;
  for (const TagItem& t : scene.tags.items) out[t.id] = tag_world_corners(t);
  return out;
}

std::vector<Eigen::Vector3d> checkerboard_inner_corners(const CheckerboardItem& b) {
  std::vector<Eigen::Vector3d> out;
  const double s = b.square_size_m;
  const Eigen::Vector3d top_left = b.centre_m - 0.5 * b.squares.x() * s * b.x_axis + 0.5 * b.squares.y() * s * b.y_axis;
  for (int r = 1; r < b.squares.y(); ++r) {
    for (int c = 1; c < b.squares.x(); ++c) out.push_back(top_left + c * s * b.x_axis - r * s * b.y_axis);
  }
  return out;
}

}  // namespace mpar::sim_rig
