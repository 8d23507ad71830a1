// SPDX-License-Identifier: Apache-2.0
// Load + sample time of a BIM model (default: the shipped corner model) at 10 mm and 5 mm spacing.
// Usage: bench_bim_model [bim yaml] [repetitions] [--json FILE]
#include <mpar/bench/json_report.hpp>
#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/bim_model/model_cloud.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  const std::string yaml = argc > 1 ? argv[1] : std::string(MPAR_PARAMS_DIR) + "/bim_corner.yaml";
  const int reps = argc > 2 ? std::max(1, std::atoi(argv[2])) : 20;
  const mpar::bim::BimModelFile file = mpar::bim::load_bim_model_file(yaml);
  std::vector<double> load_ms;
  mpar::bim::BimModel model;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    model = mpar::bim::load_bim_model(file.model);
    load_ms.push_back(ms_since(t0));
  }
  std::printf("%s: %zu meshes, %zu triangles, %.3f m^2\n", file.model.file.c_str(), model.meshes.size(),
              model.triangle_count, mpar::bim::surface_area_m2(model.meshes));
  std::printf("load (Assimp + textures): median %.2f ms over %d\n", median(load_ms), reps);
  mpar::bench::JsonReport report("bench_bim_model", "load and surface sampling of a BIM model (medians)");
  report.setting("model", file.model.file);
  report.setting("meshes", model.meshes.size());
  report.setting("triangles", model.triangle_count);
  report.setting("area_m2", mpar::bim::surface_area_m2(model.meshes));
  report.setting("repetitions", reps);
  auto& table = report.table("BIM model load and sampling", {"step", "points", "median ms"});
  table.row({"load_bim_model (Assimp + textures)", std::nan(""), median(load_ms)});
  for (double spacing : {0.01, 0.005}) {
    std::vector<double> ms;
    std::size_t points = 0;
    for (int i = 0; i < reps; ++i) {
      const auto t0 = Clock::now();
      const mpar::bim::ModelCloud c = mpar::bim::sample_model_cloud(model, spacing, static_cast<std::uint32_t>(i));
      ms.push_back(ms_since(t0));
      points = c.points_m.size();
    }
    std::printf("sample at %.0f mm: %zu points, median %.2f ms over %d\n", spacing * 1e3, points, median(ms), reps);
    char name[48];
    std::snprintf(name, sizeof name, "sample_model_cloud at %.0f mm", spacing * 1e3);
    table.row({name, points, median(ms)});
  }
  return report.write(json) ? 0 : 1;
}
