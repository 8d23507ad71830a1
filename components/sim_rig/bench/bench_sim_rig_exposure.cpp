// SPDX-License-Identifier: Apache-2.0
// Cost of the camera exposure model: ms per SimRig::step of the planar wall (1280x720 RGB, no
// depth) with a rig moving at 0.5 m/s along the wall, for 1, 3 and 5 exposure samples (10 ms
// exposure), with a new projector frame submitted every step (as the node does).
// Usage: bench_sim_rig_exposure [frames]
#include <mpar/sim_rig/sim_rig.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  using namespace mpar::sim_rig;
  using clock = std::chrono::steady_clock;
  const int frames = argc > 1 ? std::atoi(argv[1]) : 60;
  RigDescription rig = load_rig(std::string(MPAR_PARAMS_DIR) + "/sim_rig.yaml");
  rig.trajectory.type = TrajectoryType::motion;
  rig.trajectory.anchor = TrajectoryAnchor::camera;
  rig.trajectory.motion.T_world_start = mpar::render::look_at({0.0, 0.0, 1.2}, {0.0, 0.0, 0.0}, {0, 1, 0});
  MotionSegment lateral;
  lateral.kind = MotionKind::lateral;
  lateral.name = "lateral_0.5";
  lateral.repetitions = 20;
  rig.trajectory.motion.segments = {lateral};
  const SceneDescription scene = load_scene(std::string(MPAR_PARAMS_DIR) + "/scene_planar_wall.yaml");
  const auto& kp = rig.truth.projector;
  std::vector<cv::Mat> projector_frames;
  for (int i = 0; i < 4; ++i) {
    cv::Mat f(kp.height, kp.width, CV_8UC3, cv::Scalar::all(0));
    cv::rectangle(f, cv::Rect(300 + 200 * i, 200, 900, 600), cv::Scalar(40, 220, 60 * i), cv::FILLED);
    projector_frames.push_back(f);
  }
  std::printf("samples | median step ms | mean step ms | mean rgb ms\n");
  for (const int samples : {1, 3, 5}) {
    SimRigOptions o;
    o.render_depth = false;
    o.camera.exposure_s = samples > 1 ? 0.010 : 0.0;
    o.camera.exposure_samples = samples;
    SimRig sim(scene, rig, o);
    sim.step(0.0);  // shader JIT
    std::vector<double> ms;
    double rgb_ms = 0.0;
    for (int k = 1; k <= frames; ++k) {
      const double t = k / 30.0;
      sim.submit_projector_image(static_cast<std::uint64_t>(k), projector_frames[static_cast<std::size_t>(k % 4)],
                                 t - 1.0 / 30.0 + 0.005);
      const auto t0 = clock::now();
      const SimFrame f = sim.step(t);
      ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
      rgb_ms += f.timings.rgb_render_ms;
    }
    double mean = 0.0;
    for (double v : ms) mean += v / static_cast<double>(ms.size());
    std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
    std::printf("%7d | %14.1f | %12.1f | %11.1f\n", samples, ms[ms.size() / 2], mean, rgb_ms / frames);
  }
  return 0;
}
