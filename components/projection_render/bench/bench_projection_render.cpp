// SPDX-License-Identifier: Apache-2.0
// bench_projection_render [frames] [max_anisotropy] [--json FILE]: 1920x1080 projector frames of the corner
// scene (params/scene_corner.yaml) from a moving projector, textured and line-pattern modes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include <mpar/bench/json_report.hpp>

#include "mpar/projection_render/generator.hpp"
#include "mpar/sim_rig/scene_geometry.hpp"

namespace {

using namespace mpar;

struct Row {
  std::string name;
  std::vector<double> total_ms, render_ms, cpu_ms;
};

// CPU time of the whole process (this thread and llvmpipe's): a load-independent cost figure.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(q * (v.size() - 1) + 0.5, 0.0, v.size() - 1.0));
  return v[i];
}

render::PinholeIntrinsics projector() {
  render::PinholeIntrinsics k;
  k.width = 1920;
  k.height = 1080;
  k.fx = k.fy = 1536.0;
  k.cx = 960.0;
  k.cy = 880.0;
  k.near_m = 0.1;
  k.far_m = 10.0;
  return k;
}

// Smooth motion around a view into the corner (±8 cm, a few degrees), one pose per frame.
projection_planar::PoseInput pose(int i) {
  const double s = 0.1 * i;
  const Eigen::Vector3d eye(2.0 + 0.08 * std::sin(s), 2.0 + 0.08 * std::cos(0.7 * s), 1.0 + 0.05 * std::sin(1.3 * s));
  const Eigen::Vector3d target(0.55 + 0.05 * std::cos(s), 0.55, 0.05);
  projection_planar::PoseInput p;
  p.valid = true;
  p.stamp_s = i;
  p.outcome = Outcome::success();
  p.T_world_projector = render::look_at(eye, target, Eigen::Vector3d::UnitZ());
  return p;
}

// The "BIM texture" case: every plane of the corner carries a 1024x1024 texture.
void texture_planes(std::vector<render::Mesh>& meshes) {
  cv::Mat tex(1024, 1024, CV_8UC3);
  for (int v = 0; v < tex.rows; ++v) {
    for (int u = 0; u < tex.cols; ++u) {
      const bool line = (u % 128) < 6 || (v % 128) < 6;
      tex.at<cv::Vec3b>(v, u) =
          line ? cv::Vec3b(30, 60, 200) : cv::Vec3b(200, 200, static_cast<uchar>(150 + (u * v) % 90));
    }
  }
  for (auto& m : meshes) {
    if (m.name == "floor" || m.name == "wall_a" || m.name == "wall_b") m.texture_bgr = tex;
  }
}

Row run(const std::string& name, projection_render::RenderGeneratorSettings settings,
        const std::vector<render::Mesh>& model, const projection_render::LinePattern& pattern, int frames) {
  projection_render::ProjectionRenderGenerator gen(settings, model, pattern, projector());
  cv::Mat frame;
  for (int i = 0; i < 5; ++i) gen.generate(pose(i), i, frame);  // shader compile, first-touch pages
  Row row{name, {}, {}, {}};
  int shown = 0;
  for (int i = 0; i < frames; ++i) {
    const double cpu0 = process_cpu_ms();
    const auto out = gen.generate(pose(i + 5), i + 5, frame);
    row.cpu_ms.push_back(process_cpu_ms() - cpu0);
    shown += out.content_shown() ? 1 : 0;
    row.total_ms.push_back(out.stats.total_ms);
    row.render_ms.push_back(out.stats.render_ms);
  }
  if (shown != frames) std::fprintf(stderr, "%s: only %d of %d frames showed content\n", name.c_str(), shown, frames);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string json = bench::take_json_flag(argc, argv);
  const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 200;
  const int aniso = argc > 2 ? std::atoi(argv[2]) : 4;
  const auto scene = sim_rig::load_scene(std::string(MPAR_PARAMS_DIR) + "/scene_corner.yaml");
  const std::vector<render::Mesh> corner = sim_rig::build_scene_meshes(scene);
  std::vector<render::Mesh> textured_corner = corner;
  texture_planes(textured_corner);

  projection_render::LinePattern grid = projection_render::make_grid_pattern({0.6, 0.0, 0.6}, -Eigen::Vector3d::UnitX(),
                                                                             Eigen::Vector3d::UnitZ(), {1.0, 0.8}, 0.1);
  projection_render::append(grid, projection_render::make_grid_pattern({0.0, 0.6, 0.6}, Eigen::Vector3d::UnitY(),
                                                                       Eigen::Vector3d::UnitZ(), {1.0, 0.8}, 0.1));
  projection_render::append(grid, projection_render::make_grid_pattern({0.6, 0.6, 0.0}, Eigen::Vector3d::UnitX(),
                                                                       Eigen::Vector3d::UnitY(), {1.0, 1.0}, 0.1));

  projection_render::RenderGeneratorSettings textured;
  textured.renderer.max_anisotropy = aniso;
  auto no_depth = textured;
  no_depth.textured_depth_check = false;
  auto half = textured;
  half.textured_render_scale = 0.5;
  auto line = textured;
  line.mode = projection_render::RenderMode::line_pattern;
  auto line_full = line;
  line_full.depth_map_scale = 1.0;

  // Nothing in view: what clearing and reading back a 1080p frame costs on its own.
  const std::vector<render::Mesh> out_of_view = {render::make_rectangle(
      "far_away", {50.0, 50.0, -50.0}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), {0.1, 0.1})};

  std::vector<Row> rows;
  rows.push_back(
      run("textured, nothing in view (clear, colour read-back, depth-range pass)", textured, out_of_view, {}, frames));
  rows.push_back(run("textured, corner scene (1 tag textured)", textured, corner, {}, frames));
  rows.push_back(run("textured, corner scene, no depth-range pass", no_depth, corner, {}, frames));
  rows.push_back(run("textured, all 3 planes 1024^2 textured", textured, textured_corner, {}, frames));
  rows.push_back(
      run("textured, all 3 planes 1024^2 textured, textured_render_scale 0.5", half, textured_corner, {}, frames));
  const std::string grid_text = "line pattern, 3 grids (" + std::to_string(grid.points_world_m.size()) + " points, " +
                                std::to_string(grid.segment_count()) + " lines)";
  rows.push_back(run(grid_text + ", depth map 0.5", line, corner, grid, frames));
  rows.push_back(run(grid_text + ", depth map 1.0", line_full, corner, grid, frames));

  std::printf("bench_projection_render: 1920x1080, %d frames per case, moving pose, max_anisotropy %d\n", frames,
              aniso);
  std::printf(
      "| case | median ms | p99 ms | render median ms | CPU median ms (all threads) |\n|---|---|---|---|---|\n");
  bench::JsonReport report(
      "bench_projection_render",
      "1920x1080 projector frames of the corner scene from a moving projector, textured and line-pattern modes");
  report.setting("frames_per_case", frames);
  report.setting("max_anisotropy", aniso);
  auto& table = report.table("projector frame generation",
                             {"case", "median ms", "p99 ms", "render median ms", "CPU median ms (all threads)"});
  for (const Row& r : rows) {
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f |\n", r.name.c_str(), percentile(r.total_ms, 0.5),
                percentile(r.total_ms, 0.99), percentile(r.render_ms, 0.5), percentile(r.cpu_ms, 0.5));
    table.row({r.name, percentile(r.total_ms, 0.5), percentile(r.total_ms, 0.99), percentile(r.render_ms, 0.5),
               percentile(r.cpu_ms, 0.5)});
  }
  // The shipped corner scene (second row) is the case the 25 ms target is about.
  report.target("textured corner scene, median", percentile(rows[1].total_ms, 0.5), "<=", 25.0, "ms");
  return report.write(json) ? 0 : 1;
}
