// SPDX-License-Identifier: Apache-2.0
#pragma once

// Builds the as-planned BIM model of the simulated corner scene from the scene file's numbers:
// geometry (planes, boxes, faceted cylinders) as OBJ + MTL, a texture atlas with the plan drawing
// (grids, drill points, layout line, pipe runs) on the planes, and the BIM parameter file that
// lists the same planned features in `world`.

#include <opencv2/core/mat.hpp>

#include <string>

namespace mpar::bim::corner {

struct CornerBimOptions {
  double texture_px_per_m = 400.0;
  int atlas_gap_px = 8;  ///< black texels between plane regions, so filtering never bleeds
  std::string obj_name = "corner.obj";
  std::string mtl_name = "corner.mtl";
  std::string texture_name = "corner_plan.png";
  std::string model_path_in_yaml = "bim/corner.obj";  ///< relative to the BIM YAML's directory
  double sample_spacing_m = 0.01;
  unsigned sample_seed = 1;
};

struct CornerBimFiles {
  std::string obj_text;
  std::string mtl_text;
  std::string yaml_text;
  cv::Mat texture_bgr;
};

/// Throws std::invalid_argument for a scene file it cannot read (strict keys, as sim_rig reads
/// them) or whose planes cannot carry the planned features (off every plane, on a tag).
CornerBimFiles generate_corner_bim(const std::string& scene_yaml, const CornerBimOptions& options = {});

/// Writes obj/mtl/png into out_dir and the YAML to yaml_path; throws std::runtime_error on I/O errors.
void write_corner_bim(const CornerBimFiles& files, const std::string& out_dir, const std::string& yaml_path,
                      const CornerBimOptions& options = {});

}  // namespace mpar::bim::corner
