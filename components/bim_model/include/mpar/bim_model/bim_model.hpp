// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/params/param_table.hpp>
#include <mpar/renderer/mesh.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mpar::bim {

/// Where a BIM model file sits in `world` and how densely it is sampled for registration.
struct BimModelSettings {
  std::string file;  ///< absolute, or relative to the working directory (YAML loaders resolve it)
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_rpy_deg = Eigen::Vector3d::Zero();  ///< R = Rz(yaw) Ry(pitch) Rx(roll)
  double scale = 1.0;                                          ///< model units → metres, in [kMinScale, kMaxScale]
  double sample_spacing_m = 0.01;  ///< model cloud: about one point per spacing², (0.5 mm, 0.5 m]
  std::uint32_t sample_seed = 1;

  static constexpr double kMinScale = 1e-4;
  static constexpr double kMaxScale = 1e4;
  static constexpr double kMinSpacing_m = 5e-4;  ///< exclusive
  static constexpr double kMaxSpacing_m = 0.5;
  /// Placed models whose largest extent is outside [kMinExtent_m, kMaxExtent_m] are rejected:
  /// almost always a unit mistake (mm read as m, or the reverse).
  static constexpr double kMinExtent_m = 1e-3;
  static constexpr double kMaxExtent_m = 1e3;

  /// Every rule of bim_model_parameters() broken, then the cross-field rules (a file named,
  /// translation and rotation finite), each as "<key_prefix>.<key> ..." (key_prefix may be empty).
  std::vector<std::string> violations(const std::string& key_prefix = "") const;
  /// Throws std::invalid_argument listing every violation, after `source` (a file or a node).
  void validate(const std::string& source = "") const;
  /// T_world_model from translation_m and rotation_rpy_deg (scale is not part of it).
  Eigen::Isometry3d T_world_model() const;
};

/// The parameter table of BimModelSettings: the `model:` keys of a BIM parameter file (where each
/// is required; the defaults are for code that builds the settings itself) and the README table.
const params::Table<BimModelSettings>& bim_model_parameters();

/// A BIM model placed in `world`: textured triangle meshes for rendering, bounds for checks.
struct BimModel {
  std::vector<render::Mesh> meshes;
  Eigen::AlignedBox3d bounds_world_m;
  std::size_t triangle_count = 0;
  std::string source_file;
  Eigen::Isometry3d T_world_model = Eigen::Isometry3d::Identity();
  double scale = 1.0;
};

/// Validates `settings` (std::invalid_argument listing every violation), reads the file (see
/// load_mesh_file for its errors) and rejects placed models with an absurd extent
/// (std::invalid_argument naming the file, the extent and the scale).
BimModel load_bim_model(const BimModelSettings& settings);

}  // namespace mpar::bim
