#include <mpar/bim_model/bim_model.hpp>
#include <mpar/bim_model/mesh_loader.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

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

std::vector<std::string> BimModelSettings::violations(const std::string& key_prefix) const {
  const std::string p = key_prefix.empty() ? "" : key_prefix + ".";
  std::vector<std::string> out;
  if (file.empty()) out.push_back(p + "file: must name a model file");
  if (!translation_m.allFinite()) out.push_back(p + "translation_m: must be finite (got " + fmt(translation_m) + ")");
  if (!rotation_rpy_deg.allFinite()) {
    out.push_back(p + "rotation_rpy_deg: must be finite (got " + fmt(rotation_rpy_deg) + ")");
  }
  if (!(scale >= kMinScale && scale <= kMaxScale)) {
    out.push_back(p + "scale: absurd scale " + fmt(scale) + ", must be in [" + fmt(kMinScale) + ", " + fmt(kMaxScale) +
                  "]");
  }
  if (!(sample_spacing_m > kMinSpacing_m && sample_spacing_m <= kMaxSpacing_m)) {
    out.push_back(p + "sample_spacing_m: must be in (" + fmt(kMinSpacing_m) + ", " + fmt(kMaxSpacing_m) + "] m (got " +
                  fmt(sample_spacing_m) + ")");
  }
  return out;
}

Eigen::Isometry3d BimModelSettings::T_world_model() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy_deg(rotation_rpy_deg);
  T.translation() = translation_m;
  return T;
}

BimModel load_bim_model(const BimModelSettings& settings) {
  const std::vector<std::string> bad = settings.violations();
  if (!bad.empty()) {
    std::string msg = "invalid BIM model settings for '" + settings.file + "':";
    for (const std::string& b : bad) msg += "\n  " + b;
    throw std::invalid_argument(msg);
  }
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
