// SPDX-License-Identifier: Apache-2.0
#include <mpar/bim_model/bim_model.hpp>
#include <mpar/bim_model/mesh_loader.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mpar::bim {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string fmt(const Eigen::Vector3d& v) { return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]"; }

}  // namespace

Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg) {
  const Eigen::Vector3d rad = rpy_deg * (M_PI / 180.0);
  return (Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

namespace {

/// A 3-vector member as a list of 3 numbers.
params::Field<BimModelSettings> vector3(std::string name, Eigen::Vector3d BimModelSettings::*m, std::string unit,
                                        std::string doc) {
  return params::computed<BimModelSettings, std::vector<double>>(
      std::move(name), std::move(unit), std::move(doc),
      [m](const BimModelSettings& s) {
        const Eigen::Vector3d& v = s.*m;
        return std::vector<double>{v.x(), v.y(), v.z()};
      },
      [m](BimModelSettings& s, const std::vector<double>& v) {
        if (v.size() != 3) throw std::invalid_argument("takes 3 numbers, got " + std::to_string(v.size()));
        s.*m = Eigen::Vector3d(v[0], v[1], v[2]);
      });
}

/// As the table writes a list (params::to_string).
std::string text(const Eigen::Vector3d& v) {
  return params::to_string(params::Value(std::vector<double>{v.x(), v.y(), v.z()}));
}

}  // namespace

const params::Table<BimModelSettings>& bim_model_parameters() {
  using S = BimModelSettings;
  static const params::Table<S> table = {
      params::field("file", &S::file, "", "model file (glTF/GLB, OBJ, PLY, STL, ...); in a BIM file relative to it"),
      vector3("translation_m", &S::translation_m, "m", "T_world_model: the model origin in world"),
      vector3("rotation_rpy_deg", &S::rotation_rpy_deg, "deg", "T_world_model: R = Rz(yaw) Ry(pitch) Rx(roll)"),
      params::field("scale", &S::scale, "", "model units to metres (0.001 for a model in mm)")
          .range(S::kMinScale, S::kMaxScale),
      params::field("sample_spacing_m", &S::sample_spacing_m, "m",
                    "model cloud for registration: about one point per spacing^2; finer is slower")
          .above(S::kMinSpacing_m)
          .at_most(S::kMaxSpacing_m),
      params::field("sample_seed", &S::sample_seed, "",
                    "jitter of the model cloud's lattice cells (same seed, same cloud)"),
  };
  return table;
}

std::vector<std::string> BimModelSettings::violations(const std::string& key_prefix) const {
  const std::string p = key_prefix.empty() ? "" : key_prefix + ".";
  std::vector<std::string> out = params::violations(bim_model_parameters(), *this, p);
  if (file.empty()) out.push_back(p + "file = \"\": must name a model file");
  // NaN is already reported by the table's rules; infinity is not.
  if (!translation_m.hasNaN() && !translation_m.allFinite()) {
    out.push_back(p + "translation_m = " + text(translation_m) + ": must be finite");
  }
  if (!rotation_rpy_deg.hasNaN() && !rotation_rpy_deg.allFinite()) {
    out.push_back(p + "rotation_rpy_deg = " + text(rotation_rpy_deg) + ": must be finite");
  }
  return out;
}

void BimModelSettings::validate(const std::string& source) const {
  params::throw_if_any(source.empty() ? "BIM model settings for '" + file + "'" : source, violations());
}

Eigen::Isometry3d BimModelSettings::T_world_model() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy_deg(rotation_rpy_deg);
  T.translation() = translation_m;
  return T;
}

BimModel load_bim_model(const BimModelSettings& settings) {
  settings.validate();
  BimModel model;
  model.source_file = settings.file;
  model.T_world_model = settings.T_world_model();
  model.scale = settings.scale;
  model.meshes = load_mesh_file(settings.file, model.T_world_model, settings.scale);
  for (const render::Mesh& m : model.meshes) {
    model.triangle_count += m.indices.size() / 3;
    for (std::uint32_t i : m.indices) model.bounds_world_m.extend(m.positions_m[i].cast<double>());
  }
  const Eigen::Vector3d extent = model.bounds_world_m.sizes();
  const double largest = extent.maxCoeff();
  if (largest > BimModelSettings::kMaxExtent_m || largest < BimModelSettings::kMinExtent_m) {
    throw std::invalid_argument(settings.file + ": placed model extent " + fmt(extent) + " m (scale " +
                                fmt(settings.scale) + "): its largest dimension must be in [" +
                                fmt(BimModelSettings::kMinExtent_m) + ", " + fmt(BimModelSettings::kMaxExtent_m) +
                                "] m; check the model's units and the scale");
  }
  return model;
}

}  // namespace mpar::bim
