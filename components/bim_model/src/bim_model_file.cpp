// SPDX-License-Identifier: Apache-2.0
#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/bim_model/surface_query.hpp>

#include "strict_yaml.hpp"

#include <filesystem>
#include <set>
#include <sstream>

namespace mpar::bim {
namespace {

namespace fs = std::filesystem;

bool colour_ok(const Eigen::Vector3d& c) { return (c.array() >= 0.0).all() && (c.array() <= 1.0).all(); }

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string fmt(const Eigen::Vector3d& v) { return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]"; }

void read_planned(yaml::Map& planned, PlannedFeatures& out, yaml::Problems& problems) {
  std::set<std::string> names;
  auto check_name = [&](const std::string& key, const std::string& name) {
    if (name.empty()) {
      problems.add(key + ".name", "must not be empty");
    } else if (!names.insert(name).second) {
      problems.add(key + ".name", "duplicate feature name '" + name + "'");
    }
  };
  std::size_t i = 0;
  for (yaml::Map& r : planned.map_list("points", false)) {
    const std::string key = planned.key_path("points") + "[" + std::to_string(i++) + "]";
    PlannedPoint p;
    r.text("name", p.name, true);
    r.vec3("position_m", p.position_m, true);
    r.text("surface", p.surface, false);
    r.vec3("colour_rgb", p.colour_rgb, false);
    r.reject_unknown();
    check_name(key, p.name);
    if (!colour_ok(p.colour_rgb)) problems.add(key + ".colour_rgb", "each channel must be in [0, 1]");
    out.points.push_back(p);
  }
  i = 0;
  for (yaml::Map& r : planned.map_list("polylines", false)) {
    const std::string key = planned.key_path("polylines") + "[" + std::to_string(i++) + "]";
    PlannedPolyline l;
    r.text("name", l.name, true);
    const std::size_t before = problems.count();
    r.vec3_list("points_m", l.points_m, true);
    const bool points_read = problems.count() == before;
    r.flag("closed", l.closed, false);
    r.text("surface", l.surface, false);
    r.vec3("colour_rgb", l.colour_rgb, false);
    r.reject_unknown();
    check_name(key, l.name);
    if (points_read && l.points_m.size() < 2) {
      problems.add(key + ".points_m",
                   "a polyline needs at least 2 points (got " + std::to_string(l.points_m.size()) + ")");
    }
    if (!colour_ok(l.colour_rgb)) problems.add(key + ".colour_rgb", "each channel must be in [0, 1]");
    out.polylines.push_back(l);
  }
  planned.reject_unknown();
}

}  // namespace

BimModelFile load_bim_model_file(const std::string& yaml_path) {
  yaml::Problems problems(yaml_path);
  const auto root_node = yaml::load_root_map(yaml_path, problems);
  problems.throw_if_any("BIM model file");
  BimModelFile out;
  out.source_file = yaml_path;
  yaml::Map root(*root_node, "", &problems);
  root.text("name", out.name, true);
  if (auto m = root.map("model", true)) {
    BimModelSettings& s = out.model;
    m->text("file", s.file, true);
    m->vec3("translation_m", s.translation_m, true);
    m->vec3("rotation_rpy_deg", s.rotation_rpy_deg, true);
    m->number("scale", s.scale, true);
    m->number("sample_spacing_m", s.sample_spacing_m, true);
    m->unsigned32("sample_seed", s.sample_seed, true);
    m->reject_unknown();
    if (!s.file.empty() && fs::path(s.file).is_relative()) {
      s.file = (fs::path(yaml_path).parent_path() / s.file).lexically_normal().string();
    }
    problems.add_keyed(s.violations("model"));
    if (!s.file.empty() && !fs::is_regular_file(s.file))
      problems.add("model.file", "model file does not exist: " + s.file);
  }
  if (auto p = root.map("planned", true)) read_planned(*p, out.planned, problems);
  root.reject_unknown();
  problems.throw_if_any("BIM model file");
  return out;
}

std::vector<std::string> planned_feature_violations(const PlannedFeatures& planned, const BimModel& model,
                                                    double tolerance_m) {
  std::vector<std::string> out;
  auto check = [&](const std::string& key, const Eigen::Vector3d& p, const std::string& surface) {
    const auto hit = closest_surface_point(model, p, surface);
    if (!hit) {
      out.push_back(key + ": no surface named '" + surface + "' in " + model.source_file);
      return false;
    }
    if (hit->distance_m > tolerance_m) {
      out.push_back(key + ": " + fmt(p) + " is " + fmt(hit->distance_m) + " m off the " +
                    (surface.empty() ? std::string("model") : "surface '" + surface + "'") + " (tolerance " +
                    fmt(tolerance_m) + " m)");
      return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < planned.points.size(); ++i) {
    check("planned.points[" + std::to_string(i) + "] (" + planned.points[i].name + ")", planned.points[i].position_m,
          planned.points[i].surface);
  }
  constexpr int kInnerChecks = 8;
  for (std::size_t i = 0; i < planned.polylines.size(); ++i) {
    const PlannedPolyline& l = planned.polylines[i];
    const std::string key = "planned.polylines[" + std::to_string(i) + "] (" + l.name + ")";
    const std::size_t segments = l.closed ? l.points_m.size() : l.points_m.size() - 1;
    for (std::size_t s = 0; s < segments && l.points_m.size() >= 2; ++s) {
      const Eigen::Vector3d& a = l.points_m[s];
      const Eigen::Vector3d& b = l.points_m[(s + 1) % l.points_m.size()];
      for (int k = 0; k <= kInnerChecks + 1; ++k) {
        const double f = static_cast<double>(k) / (kInnerChecks + 1);
        if (!check(key + " segment " + std::to_string(s), a + f * (b - a), l.surface)) break;
      }
    }
  }
  return out;
}

}  // namespace mpar::bim
