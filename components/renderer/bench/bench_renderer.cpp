// SPDX-License-Identifier: Apache-2.0
// Prints render times of the renderer alone (no noise, no point cloud) for typical sizes.
#include <mpar/bench/json_report.hpp>
#include <mpar/renderer/renderer.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>

// Usage: bench_renderer [max_anisotropy] [projector_mipmaps 0|1] [--json FILE]
int main(int argc, char** argv) {
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  using namespace mpar::render;
  RendererSettings settings;
  if (argc > 1) settings.max_anisotropy = std::atoi(argv[1]);
  if (argc > 2) settings.projector_mipmaps = std::atoi(argv[2]) != 0;
  Renderer r(settings);
  std::printf("max_anisotropy %d, projector_mipmaps %d\n", settings.max_anisotropy, settings.projector_mipmaps ? 1 : 0);
  Mesh wall = make_rectangle("wall", {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {4.0, 3.0});
  wall.texture_bgr = cv::Mat(1024, 1024, CV_8UC3, cv::Scalar(200, 180, 160));
  r.add_mesh(wall);
  for (int i = 0; i < 20; ++i) r.add_mesh(make_cylinder("c", {0.1 * i - 1.0, -1.0, 0.0}, {0, 1, 0}, 0.05, 0.5, 64));
  PinholeIntrinsics rgb{912, 912, 639.5, 359.5, 1280, 720, 0.1, 10};
  PinholeIntrinsics depth{504, 504, 319.5, 287.5, 640, 576, 0.25, 5};
  PinholeIntrinsics proj{1450, 1450, 959.5, 810, 1920, 1080, 0.1, 10};
  cv::Mat frame(1080, 1920, CV_8UC3, cv::Scalar(40, 200, 90));
  Lighting light;
  std::printf("backend: %s\n", r.backend_description().c_str());
  mpar::bench::JsonReport report(
      "bench_renderer", "renderer alone (no noise, no cloud): 1024^2-textured wall + 20 cylinders, 60 frames per case");
  report.setting("max_anisotropy", settings.max_anisotropy);
  report.setting("projector_mipmaps", settings.projector_mipmaps);
  report.setting("backend", r.backend_description());
  auto& table = report.table("render time per frame", {"case", "ms/frame", "fps"});
  std::printf("%-44s %10s %10s\n", "case", "ms/frame", "fps");
  auto time = [&](const char* name, auto&& fn) {
    fn(0);
    const int n = 60;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) fn(i + 1);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / n;
    std::printf("%-44s %10.2f %10.1f\n", name, ms, 1000.0 / ms);
    table.row({name, ms, 1000.0 / ms});
  };
  const auto pose = [](int i) { return look_at({0.001 * i, 0.1, 1.2}, {0, 0, 0}, {0, 1, 0}).inverse(); };
  r.set_projector_enabled(false);
  time("rgb 1280x720 colour, no projector", [&](int i) { r.render(rgb, pose(i), light, true, false); });
  time("depth 640x576 z only", [&](int i) { r.render(depth, pose(i), light, false, true); });
  r.set_projector_enabled(true);
  r.set_projector_image(frame);
  time(settings.projector_mipmaps ? "projector frame upload 1920x1080 + mipmaps" : "projector frame upload 1920x1080",
       [&](int) { r.set_projector_image(frame); });
  time("rgb colour, projector, static pose", [&](int) {
    r.set_projector_pose(proj, pose(0));
    r.render(rgb, pose(0), light, true, false);
  });
  time("rgb colour, projector, moving (shadow map)", [&](int i) {
    r.set_projector_pose(proj, pose(i));
    r.render(rgb, pose(i), light, true, false);
  });
  return report.write(json) ? 0 : 1;
}
