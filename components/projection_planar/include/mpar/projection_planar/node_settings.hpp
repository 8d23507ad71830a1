// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <mpar/params/param_table.hpp>

namespace mpar::projection_planar {

/// The parameters every projection generator node has besides the fail-safe's (node_common's
/// ProjectionNode: projection_planar and projection_render). Middleware-free so that the README
/// table tests need no node. All read at start-up.
struct GeneratorNodeSettings {
  /// Projector camera_info YAML; empty = the latched projector/camera_info topic.
  std::string projector_info_file;
  std::string projector_frame = "projector_optical_frame";  ///< frame_id of projector/image
  double watchdog_rate_hz = 30.0;                           ///< how often a stale projection is checked and darkened

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projection generator node settings") const;
};

/// The parameter table of GeneratorNodeSettings.
const params::Table<GeneratorNodeSettings>& generator_node_parameters();

/// The projection_planar node's own parameter (the content); its warp settings are WarpSettings.
struct PlanarNodeSettings {
  std::string content_file = "params/content_planar.yaml";  ///< content YAML (share-relative or absolute)

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projection_planar node settings") const;
};

/// The parameter table of PlanarNodeSettings.
const params::Table<PlanarNodeSettings>& planar_node_parameters();

}  // namespace mpar::projection_planar
