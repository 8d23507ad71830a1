// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/scene.hpp>

#include "yaml_params.hpp"

#include <filesystem>

namespace mpar::sim_rig {

SceneDescription load_scene(const std::string& file) {
  ErrorList errors(file);
  SceneDescription scene;
  scene.source_file = file;
  const auto root_node = load_yaml_map(file, errors);
  errors.throw_if_any("scene file");
  MapReader root(*root_node, "", &errors);
  root.read("name", scene.name, true);
  const std::filesystem::path base = std::filesystem::path(file).parent_path();

  for (MapReader& r : root.map_list("planes", false)) {
    PlaneItem p;
    r.read("name", p.name, true);
    r.read("centre_m", p.centre_m, true);
    r.read("x_axis", p.x_axis, false);
    r.read("y_axis", p.y_axis, false);
    r.read("size_m", p.size_m, true);
    r.read("albedo_rgb", p.albedo_rgb, false);
    r.read("decal_layer", p.decal_layer, false);
    r.finish();
    scene.planes.push_back(p);
  }
  for (MapReader& r : root.map_list("boxes", false)) {
    BoxItem b;
    r.read("name", b.name, true);
    r.read("centre_m", b.centre_m, true);
    r.read("rotation_rpy_deg", b.rotation_rpy_deg, false);
    r.read("size_m", b.size_m, true);
    r.read("albedo_rgb", b.albedo_rgb, false);
    r.finish();
    scene.boxes.push_back(b);
  }
  for (MapReader& r : root.map_list("cylinders", false)) {
    CylinderItem c;
    r.read("name", c.name, true);
    r.read("base_centre_m", c.base_centre_m, true);
    r.read("axis", c.axis, false);
    r.read("radius_m", c.radius_m, true);
    r.read("height_m", c.height_m, true);
    r.read("albedo_rgb", c.albedo_rgb, false);
    r.read("segments", c.segments, false);
    r.finish();
    scene.cylinders.push_back(c);
  }
  if (auto t = root.map("tags", false)) {
    t->read("family", scene.tags.family, true);
    t->read("size_m", scene.tags.size_m, true);
    t->read("px_per_cell", scene.tags.px_per_cell, false);
    t->read("decal_layer", scene.tags.decal_layer, false);
    for (MapReader& r : t->map_list("items", true)) {
      TagItem item;
      item.size_m = scene.tags.size_m;
      r.read("id", item.id, true);
      r.read("centre_m", item.centre_m, true);
      r.read("x_axis", item.x_axis, false);
      r.read("y_axis", item.y_axis, false);
      r.read("size_m", item.size_m, false);
      r.finish();
      scene.tags.items.push_back(item);
    }
    t->finish();
  }
  for (MapReader& r : root.map_list("checkerboards", false)) {
    CheckerboardItem b;
    r.read("name", b.name, true);
    r.read("centre_m", b.centre_m, true);
    r.read("x_axis", b.x_axis, false);
    r.read("y_axis", b.y_axis, false);
    r.read("squares_x", b.squares.x(), true);
    r.read("squares_y", b.squares.y(), true);
    r.read("square_size_m", b.square_size_m, true);
    r.read("margin_m", b.margin_m, false);
    r.read("px_per_square", b.px_per_square, false);
    r.read("decal_layer", b.decal_layer, false);
    r.finish();
    scene.checkerboards.push_back(b);
  }
  for (MapReader& r : root.map_list("meshes", false)) {
    MeshItem m;
    r.read("name", m.name, true);
    r.read("file", m.file, true);
    if (!m.file.empty() && std::filesystem::path(m.file).is_relative())
      m.file = (base / m.file).lexically_normal().string();
    r.read("translation_m", m.translation_m, false);
    r.read("rotation_rpy_deg", m.rotation_rpy_deg, false);
    r.read("scale", m.scale, false);
    r.read("albedo_rgb", m.albedo_rgb, false);
    r.finish();
    scene.meshes.push_back(m);
  }
  root.finish();
  // Rule checks only make sense on what parsed; report parse problems and rule violations together.
  errors.add_all(scene.violations());
  errors.throw_if_any("scene file");
  return scene;
}

}  // namespace mpar::sim_rig
