// SPDX-License-Identifier: Apache-2.0
#include "icp_tracker_node_settings.hpp"

#include <vector>

namespace mpar::icp {

const params::Table<IcpNodeSettings>& icp_node_parameters() {
  using S = IcpNodeSettings;
  static const params::Table<S> table = {
      params::field("bim_file", &S::bim_file, "", "BIM model file whose sampled cloud is the registration target"),
      params::field("model_sample_spacing_m", &S::model_sample_spacing_m, "m",
                    "spacing of the model cloud: denser = more model points to thin (0 = the file's "
                    "sample_spacing_m; else >= 0.001)")
          .range(0.0, 0.5),
      params::field("world_frame", &S::world_frame, "", "frame of the published poses"),
      params::field("camera_frame", &S::camera_frame, "",
                    "RGB camera frame: parent of depth and projector in tf_static"),
      params::field("depth_frame", &S::depth_frame, "", "depth camera frame of camera/depth/points"),
      params::field("projector_frame", &S::projector_frame, "", "projector frame"),
      params::field("max_tag_pose_age_s", &S::max_tag_pose_age_s, "s",
                    "a tag pose farther than this from the cloud's stamp does not initialise")
          .range(0.0, 10.0)
          .live(),
      params::field("tag_sync_tolerance_s", &S::tag_sync_tolerance_s, "s",
                    "while not tracking, a cloud waits for a tag status stamped at most this before it")
          .range(0.0, 1.0)
          .live(),
      params::field("max_hold_s", &S::max_hold_s, "s",
                    "wall time a cloud waits for the calibration or its frame's tag status (0 = never hold); keep "
                    "it above planar_pose's camera_info_wait_s plus the detector's time")
          .range(0.0, 10.0),
  };
  return table;
}

void IcpNodeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(icp_node_parameters(), *this);
  // Below 1 mm the model cloud of a room would not fit in memory.
  if (model_sample_spacing_m != 0.0 && model_sample_spacing_m < 0.001) {
    errors.push_back("model_sample_spacing_m = " + params::to_string(model_sample_spacing_m) +
                     ": must be 0 (the file's) or >= 0.001");
  }
  params::throw_if_any(source.empty() ? "icp_tracker node settings" : source, errors);
}

}  // namespace mpar::icp
