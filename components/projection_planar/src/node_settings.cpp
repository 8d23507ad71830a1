// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_planar/node_settings.hpp"

namespace mpar::projection_planar {

const params::Table<GeneratorNodeSettings>& generator_node_parameters() {
  using S = GeneratorNodeSettings;
  static const params::Table<S> table = {
      params::field("projector_info_file", &S::projector_info_file, "",
                    "projector camera_info YAML; empty = the latched projector/camera_info topic"),
      params::field("projector_frame", &S::projector_frame, "", "frame_id of projector/image"),
      params::field("watchdog_rate_hz", &S::watchdog_rate_hz, "Hz",
                    "rate at which a projection without new poses is checked and turned dark once stale")
          .range(1.0, 1000.0),
  };
  return table;
}

void GeneratorNodeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(generator_node_parameters(), *this);
  if (projector_frame.empty()) errors.push_back("projector_frame = \"\": must not be empty");
  params::throw_if_any(source, errors);
}

const params::Table<PlanarNodeSettings>& planar_node_parameters() {
  using S = PlanarNodeSettings;
  static const params::Table<S> table = {
      params::field("content_file", &S::content_file, "", "content YAML: the items and their world corners"),
  };
  return table;
}

void PlanarNodeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(planar_node_parameters(), *this);
  if (content_file.empty()) errors.push_back("content_file = \"\": must name a content file");
  params::throw_if_any(source, errors);
}

}  // namespace mpar::projection_planar
