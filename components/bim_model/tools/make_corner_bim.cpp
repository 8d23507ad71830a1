// SPDX-License-Identifier: Apache-2.0
// Regenerates the shipped as-planned BIM of the corner scene:
//   make_corner_bim [scene.yaml] [output dir for obj/mtl/png] [bim yaml]
// Defaults: params/scene_corner.yaml, params/bim/, params/bim_corner.yaml of the source tree.
#include "corner_generator.hpp"

#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  const std::string params = MPAR_PARAMS_DIR;
  const std::string scene = argc > 1 ? argv[1] : params + "/scene_corner.yaml";
  const std::string out_dir = argc > 2 ? argv[2] : params + "/bim";
  const std::string yaml = argc > 3 ? argv[3] : params + "/bim_corner.yaml";
  try {
    const auto files = mpar::bim::corner::generate_corner_bim(scene);
    mpar::bim::corner::write_corner_bim(files, out_dir, yaml);
    std::printf("wrote %s/{corner.obj, corner.mtl, corner_plan.png} (%dx%d texels) and %s\n", out_dir.c_str(),
                files.texture_bgr.cols, files.texture_bgr.rows, yaml.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_corner_bim: %s\n", e.what());
    return 1;
  }
  return 0;
}
