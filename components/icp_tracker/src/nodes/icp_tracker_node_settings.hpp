// SPDX-License-Identifier: Apache-2.0
#pragma once

// The icp_tracker node's own parameters (model, frames, synchronisation), next to IcpSettings'
// (icp_parameters()): every parameter the node declares comes from one of the two tables.

#include <string>

#include <mpar/params/param_table.hpp>

namespace mpar::icp {

struct IcpNodeSettings {
  std::string bim_file = "params/bim_corner.yaml";  ///< the BIM model file (resolved in the share directory)
  /// Spacing of the model cloud sampled from the BIM model; 0 = the file's sample_spacing_m.
  double model_sample_spacing_m = 0.0;
  std::string world_frame = "world";
  std::string camera_frame = "camera_optical_frame";
  std::string depth_frame = "depth_optical_frame";
  std::string projector_frame = "projector_optical_frame";
  /// A tag pose farther than this from the cloud's stamp does not initialise.
  double max_tag_pose_age_s = 0.1;
  /// While not tracking, a cloud waits for a tag status stamped no more than this before it.
  double tag_sync_tolerance_s = 0.005;
  /// Wall time a cloud may wait for the calibration or its frame's tag status; 0 = never hold.
  double max_hold_s = 0.5;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of IcpNodeSettings (the README's node table comes from it).
const params::Table<IcpNodeSettings>& icp_node_parameters();

}  // namespace mpar::icp
