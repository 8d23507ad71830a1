// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/check_settings.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <mpar/planar_pose/yaml_reader.hpp>

namespace mpar::projection_check {
namespace {

using planar_pose::detail::YamlReader;

// One settings block of the surfaces file read through its parameter table: every key must be a
// row of the table and of the row's type, so the file accepts exactly what the table documents.
template <class S>
S read_block(YamlReader& reader, const YAML::Node& node, const std::string& path, const params::Table<S>& table) {
  S s;
  if (!node.IsMap()) {
    reader.error(path, "must be a map");
    return s;
  }
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const auto row = std::find_if(table.begin(), table.end(), [&](const auto& f) { return f.name == key; });
    if (row == table.end()) {
      reader.error(path + "." + key, "unknown key");
      continue;
    }
    const params::Value current = row->get(s);
    try {
      if (std::holds_alternative<bool>(current)) {
        row->set(s, kv.second.as<bool>());
      } else if (std::holds_alternative<std::int64_t>(current)) {
        row->set(s, kv.second.as<std::int64_t>());
      } else if (std::holds_alternative<double>(current)) {
        row->set(s, kv.second.as<double>());
      } else if (std::holds_alternative<std::string>(current)) {
        row->set(s, kv.second.as<std::string>());
      } else {
        reader.error(path + "." + key, "list values are not read from a surfaces file");
      }
    } catch (const std::exception&) {
      reader.error(path + "." + key, "must be a " + params::type_name(current));
    }
  }
  for (const auto& v : params::violations(table, s)) reader.error(path, v);
  return s;
}

Eigen::Matrix3d rotation_rpy_deg(double roll, double pitch, double yaw) {
  const double d = M_PI / 180.0;
  return (Eigen::AngleAxisd(yaw * d, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch * d, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll * d, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

const char* mapping_name(SurfaceMapping mapping) {
  return mapping == SurfaceMapping::homography ? "homography" : "ray_cast";
}

std::vector<CheckSurface> parse_check_surfaces(const std::string& text, const std::string& source) {
  YamlReader reader(source);
  const YAML::Node root = planar_pose::detail::load_yaml_text(text, source);
  std::vector<CheckSurface> out;
  if (!reader.check_map(root, "", {"surfaces"})) reader.finish();
  const YAML::Node list = root["surfaces"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    reader.error("surfaces", "must be a non-empty list");
    reader.finish();
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "surfaces[" + std::to_string(i) + "]";
    const YAML::Node n = list[i];
    if (!reader.check_map(n, path, {"name", "mapping", "T_world_surface", "dots", "projected_tag"})) continue;
    CheckSurface s;
    s.name = reader.text(n, path, "name").value_or("");
    if (s.name.empty()) {
      reader.error(path + ".name", "must not be empty");
    } else if (!names.insert(s.name).second) {
      reader.error(path + ".name", "'" + s.name + "' is used twice");
    }
    const std::string mapping = reader.text(n, path, "mapping").value_or("homography");
    if (mapping == "homography") {
      s.mapping = SurfaceMapping::homography;
    } else if (mapping == "ray_cast") {
      s.mapping = SurfaceMapping::ray_cast;
    } else {
      reader.error(path + ".mapping", "'" + mapping + "' must be homography or ray_cast");
    }
    if (reader.has(n, "T_world_surface")) {
      const YAML::Node t = n["T_world_surface"];
      const std::string tp = path + ".T_world_surface";
      if (reader.check_map(t, tp, {"translation_m", "rotation_rpy_deg"})) {
        const auto tr = reader.numbers(t, tp, "translation_m", 3);
        const auto rpy = reader.numbers(t, tp, "rotation_rpy_deg", 3);
        if (tr && rpy) {
          s.T_world_surface.translation() = Eigen::Vector3d((*tr)[0], (*tr)[1], (*tr)[2]);
          s.T_world_surface.linear() = rotation_rpy_deg((*rpy)[0], (*rpy)[1], (*rpy)[2]);
        }
      }
    }
    if (s.mapping == SurfaceMapping::homography && !s.T_world_surface.isApprox(Eigen::Isometry3d::Identity(), 1e-12))
      reader.error(path + ".T_world_surface", "a homography surface is the tag map's plane: must be the identity");
    if (reader.has(n, "dots")) {
      s.dots = read_block(reader, n["dots"], path + ".dots", mark_parameters());
      try {
        s.dots.validate(path + ".dots");
      } catch (const std::invalid_argument& e) {
        reader.error(path + ".dots", e.what());
      }
    } else {
      reader.error(path + ".dots", "required");
    }
    if (reader.has(n, "projected_tag")) {
      s.has_tag = true;
      s.tag = read_block(reader, n["projected_tag"], path + ".projected_tag", projected_tag_parameters());
      try {
        s.tag.validate(path + ".projected_tag");
      } catch (const std::invalid_argument& e) {
        reader.error(path + ".projected_tag", e.what());
      }
    }
    out.push_back(s);
  }
  reader.finish();
  return out;
}

std::vector<CheckSurface> load_check_surfaces(const std::string& path) {
  return parse_check_surfaces(planar_pose::detail::read_text_file(path), path);
}

const params::Table<CheckNodeSettings>& check_node_parameters() {
  using S = CheckNodeSettings;
  static const params::Table<S> table{
      params::field("surfaces_file", &S::surfaces_file, "", "surfaces and their planned marks (YAML)"),
      params::field("tag_map_file", &S::tag_map_file, "", "the physical tags (for the homography surfaces)"),
      params::field("bim_file", &S::bim_file, "",
                    "as-planned model: marks its meshes hide from the projector or camera are left out; empty = none"),
      params::field("projector_info_file", &S::projector_info_file, "",
                    "projector camera_info YAML; empty = the latched projector/camera_info topic"),
      params::field("extrinsics_file", &S::extrinsics_file, "",
                    "camera -> projector extrinsic YAML; empty = tf_static camera_frame -> projector_frame"),
      params::field("run_label", &S::run_label, "", "the CSV's run column"),
      params::field("csv_file", &S::csv_file, "", "one row per mark per check; empty = none"),
      params::field("report_dir", &S::report_dir, "", "the report written when the node stops; empty = none"),
      params::field("ground_truth", &S::ground_truth, "",
                    "simulator only: the true projector pose and intrinsics give the truth columns"),
      params::field("ground_truth_suffix", &S::ground_truth_suffix, "", "suffix of the ground-truth tf frames"),
      params::field("world_frame", &S::world_frame, "", "parent frame of the ground-truth tf"),
      params::field("camera_frame", &S::camera_frame, "", "tf_static parent of the projector (the correction's)"),
      params::field("projector_frame", &S::projector_frame, "", "tf_static child (the projector optical frame)"),
      params::field("correction", &S::correction, "",
                    "feed the marks to the corrector, publish the corrected calibration"),
      params::field("max_motion_mm", &S::max_motion_mm, "mm", "camera motion between reference and marks frame allowed")
          .above(0.0),
      params::field("max_motion_deg", &S::max_motion_deg, "deg", "camera rotation between reference and marks frame")
          .above(0.0),
      params::field("measure_timeout_s", &S::measure_timeout_s, "s",
                    "a marks frame waits this long for its detections and pose")
          .above(0.0),
  };
  return table;
}

void CheckNodeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(check_node_parameters(), *this);
  if (surfaces_file.empty()) errors.push_back("surfaces_file = '': must name a file");
  if (run_label.empty()) errors.push_back("run_label = '': must not be empty (the report groups by it)");
  params::throw_if_any(source, errors);
}

}  // namespace mpar::projection_check
