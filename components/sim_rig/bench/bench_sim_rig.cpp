// SPDX-License-Identifier: Apache-2.0
// Frames per second of SimRig::step (1280x720 RGB + 640x576 depth, projective texturing on, a new
// projector frame every step, moving rig, noise on) with the shipped scene and rig files.
// Usage: bench_sim_rig [frames] [scene file] [moving|static] [linear|nearest] [shadow_map_scale]
//                      [max_anisotropy] [--json FILE]
//   static: fixed rig pose (shadow map reused); nearest: RendererSettings::projector_nearest.
#include <mpar/bench/json_report.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

#include <opencv2/imgproc.hpp>

#include <sys/resource.h>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

// User + system CPU time of the whole process (all llvmpipe threads), in ms.
double process_cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1e3 * (u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-3 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mpar::sim_rig;
  using clock = std::chrono::steady_clock;
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  const int frames = argc > 1 ? std::atoi(argv[1]) : 120;
  const std::string scene_file = argc > 2 ? argv[2] : std::string(MPAR_PARAMS_DIR) + "/scene_planar_wall.yaml";
  const std::string rig_file = std::string(MPAR_PARAMS_DIR) + "/sim_rig.yaml";
  RigDescription rig = load_rig(rig_file);
  const bool static_pose = argc > 3 && std::string(argv[3]) == "static";
  // Random motion moves the rig every step, so the shadow map is re-rendered every frame.
  rig.trajectory.type = static_pose ? TrajectoryType::fixed : TrajectoryType::random;
  if (static_pose) rig.trajectory.fixed.dwell_s = 1e9;
  const auto t_setup = clock::now();
  SimRigOptions options;
  options.renderer.projector_nearest = argc > 4 && std::string(argv[4]) == "nearest";
  if (argc > 5) options.renderer.shadow_map_scale = std::atof(argv[5]);
  if (argc > 6) options.renderer.max_anisotropy = std::atoi(argv[6]);
  SimRig sim(load_scene(scene_file), rig, options);
  const double setup_ms = std::chrono::duration<double, std::milli>(clock::now() - t_setup).count();
  const auto& kp = rig.truth.projector;
  std::vector<cv::Mat> projector_frames;
  for (int i = 0; i < 4; ++i) {
    cv::Mat f(kp.height, kp.width, CV_8UC3, cv::Scalar::all(0));
    cv::rectangle(f, cv::Rect(300 + 200 * i, 200, 900, 600), cv::Scalar(40, 220, 60 * i), cv::FILLED);
    projector_frames.push_back(f);
  }
  sim.set_projector_image(projector_frames[0]);
  const auto t_first = clock::now();
  sim.step(0.0);
  const double first_ms = std::chrono::duration<double, std::milli>(clock::now() - t_first).count();
  double set_ms = 0.0, step_ms = 0.0;
  const double cpu_start_ms = process_cpu_ms();
  SimStepTimings sum;
  for (int i = 0; i < frames; ++i) {
    const auto t0 = clock::now();
    sim.set_projector_image(projector_frames[static_cast<std::size_t>(i % 4)]);
    const auto t1 = clock::now();
    const SimFrame f = sim.step(0.033 * (i + 1));
    const auto t2 = clock::now();
    set_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    step_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
    if (f.image_bgr.empty()) return 1;
    sum.rgb_render_ms += f.timings.rgb_render_ms;
    sum.rgb_noise_ms += f.timings.rgb_noise_ms;
    sum.depth_render_ms += f.timings.depth_render_ms;
    sum.depth_noise_ms += f.timings.depth_noise_ms;
    sum.points_ms += f.timings.points_ms;
  }
  const double cpu_ms = (process_cpu_ms() - cpu_start_ms) / frames;
  const char* threads = std::getenv("LP_NUM_THREADS");
  std::printf("backend: %s (LP_NUM_THREADS=%s)\n", sim.renderer_description().c_str(), threads ? threads : "unset");
  std::printf("scene: %s, %d frames, %s rig, %s projector sampling, shadow map scale %.2f, anisotropy %d\n",
              scene_file.c_str(), frames, static_pose ? "static" : "moving",
              options.renderer.projector_nearest ? "nearest" : "bilinear", options.renderer.shadow_map_scale,
              options.renderer.max_anisotropy);
  std::printf("%-46s %10s %8s\n", "stage", "ms/frame", "fps");
  std::printf("%-46s %10.1f %8s\n", "setup (scene meshes, noise table, shaders)", setup_ms, "-");
  std::printf("%-46s %10.1f %8s\n", "first step (shader variants JIT)", first_ms, "-");
  std::printf("%-46s %10.2f %8s\n", "set_projector_image 1920x1080", set_ms / frames, "-");
  std::printf("%-46s %10.2f %8s\n", "  rgb render (shadow map, colour, read-back)", sum.rgb_render_ms / frames, "-");
  std::printf("%-46s %10.2f %8s\n", "  rgb blur + noise", sum.rgb_noise_ms / frames, "-");
  std::printf("%-46s %10.2f %8s\n", "  depth render + read-back", sum.depth_render_ms / frames, "-");
  std::printf("%-46s %10.2f %8s\n", "  depth noise", sum.depth_noise_ms / frames, "-");
  std::printf("%-46s %10.2f %8s\n", "  point cloud", sum.points_ms / frames, "-");
  std::printf("%-46s %10.2f %8.1f\n", "step: rgb 1280x720 + depth 640x576 + noise", step_ms / frames,
              1000.0 * frames / step_ms);
  std::printf("%-46s %10.2f %8.1f\n", "closed loop (set image + step)", (set_ms + step_ms) / frames,
              1000.0 * frames / (set_ms + step_ms));
  std::printf("%-46s %10.2f %8s\n", "process CPU time per closed-loop frame", cpu_ms, "-");
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) == 3)
    std::printf("machine load average (1 min): %.2f on %ld cores\n", load[0], sysconf(_SC_NPROCESSORS_ONLN));
  mpar::bench::JsonReport report(
      "bench_sim_rig",
      "SimRig::step: 1280x720 RGB + 640x576 depth with noise, projective texturing, new 1920x1080 "
      "projector frame every step");
  report.setting("scene", scene_file.substr(scene_file.find_last_of('/') + 1));
  report.setting("frames", frames);
  report.setting("rig", static_pose ? "static" : "moving");
  report.setting("projector_sampling", options.renderer.projector_nearest ? "nearest" : "bilinear");
  report.setting("shadow_map_scale", options.renderer.shadow_map_scale);
  report.setting("max_anisotropy", options.renderer.max_anisotropy);
  report.setting("backend", sim.renderer_description());
  auto& table = report.table("simulated rig, per frame", {"stage", "ms/frame", "fps"});
  table.row({"setup (scene meshes, noise table, shaders), once", setup_ms, std::nan("")});
  table.row({"first step (shader variants JIT), once", first_ms, std::nan("")});
  table.row({"set_projector_image 1920x1080", set_ms / frames, std::nan("")});
  table.row({"  rgb render (shadow map, colour, read-back)", sum.rgb_render_ms / frames, std::nan("")});
  table.row({"  rgb blur + noise", sum.rgb_noise_ms / frames, std::nan("")});
  table.row({"  depth render + read-back", sum.depth_render_ms / frames, std::nan("")});
  table.row({"  depth noise", sum.depth_noise_ms / frames, std::nan("")});
  table.row({"  point cloud", sum.points_ms / frames, std::nan("")});
  table.row({"step: rgb 1280x720 + depth 640x576 + noise", step_ms / frames, 1000.0 * frames / step_ms});
  table.row({"closed loop (set image + step)", (set_ms + step_ms) / frames, 1000.0 * frames / (set_ms + step_ms)});
  table.row({"process CPU time per closed-loop frame", cpu_ms, std::nan("")});
  report.target("closed loop rate", 1000.0 * frames / (set_ms + step_ms), ">=", 30.0, "fps");
  return report.write(json) ? 0 : 1;
}
