// SPDX-License-Identifier: Apache-2.0
// Pose solve time for the wall poster (14 tags, 56 corners, 0.3 px noise) at 1.2 m, and the
// accuracy the two methods reach for a few corner-noise levels and cameras.
// Usage: bench_planar_pose [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <mpar/bench/json_report.hpp>

#include "mpar/planar_pose/pose_estimator.hpp"
#include "synthetic_view.hpp"

namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mpar::planar_pose;
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  if (argc > 1) {
    std::fprintf(stderr, "usage: %s [--json FILE]\n", argv[0]);
    return 2;
  }
  mpar::bench::JsonReport report(
      "bench_planar_pose",
      "planar pose solve time (wall poster, 56 corners, 0.3 px noise, 1.2 m) and accuracy of both methods");
  auto& timing = report.table("solve_pose, 56 corners, 0.3 px noise (1000 solves per method)",
                              {"method", "median ms", "p95 ms", "max ms"});
  const std::string params = MPAR_PARAMS_DIR;
  const TagMap map = load_tag_map(params + "/tag_map_wall.yaml");
  const CameraInfo camera = testing::test_camera();
  std::mt19937 rng(1);
  const auto truth = testing::look_at_wall(1.2, 0.2, 0.05);
  std::vector<std::vector<TagObservation>> frames;
  for (int i = 0; i < 200; ++i) frames.push_back(testing::observe(map, camera, truth, 0.3, rng));
  std::printf("%-36s %10s %10s %10s\n", "pose (56 corners, 0.3 px)", "median ms", "p95 ms", "max ms");
  for (PoseMethod method : {PoseMethod::homography, PoseMethod::refined}) {
    std::vector<double> ms;
    for (int rep = 0; rep < 5; ++rep) {
      for (const auto& obs : frames) {
        const auto t0 = std::chrono::steady_clock::now();
        const PoseResult r = solve_pose(map, camera, Eigen::Isometry3d::Identity(), obs, method, PoseSettings{});
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        if (!r.has_pose()) return 1;
      }
    }
    std::printf("%-36s %10.3f %10.3f %10.3f\n", (std::string("solve_pose ") + to_string(method)).c_str(),
                percentile(ms, 0.5), percentile(ms, 0.95), percentile(ms, 1.0));
    timing.row({to_string(method), percentile(ms, 0.5), percentile(ms, 0.95), percentile(ms, 1.0)});
  }

  // Accuracy: 300 frames per row over distances 0.9-1.4 m and angles -40..40 deg. "wall" is the
  // worst wall-plane error over the poster region per frame (see testing::wall_transfer_error_m).
  std::printf("\n%-44s %-10s %9s %9s %9s %9s\n", "accuracy (300 frames, 0.9-1.4 m, -40..40 deg)", "method", "cam med",
              "cam p95", "wall med", "wall p95");
  const CameraInfo shipped = load_camera_info(params + "/calibration/camera.yaml");
  auto& accuracy =
      report.table("accuracy, 300 frames per row, 0.9-1.4 m, -40..40 deg (wall: worst wall-plane error per frame)",
                   {"camera, corner noise", "method", "camera pos median mm", "p95 mm", "wall median mm", "p95 mm"});
  for (const CameraInfo* cam : {&camera, &shipped}) {
    for (double noise : {0.1, 0.3}) {
      for (PoseMethod method : {PoseMethod::homography, PoseMethod::refined}) {
        std::mt19937 r(7);
        std::uniform_real_distribution<double> dist(0.9, 1.4), yaw(-40.0, 40.0);
        std::vector<double> cam_err, wall_err;
        for (int i = 0; i < 300; ++i) {
          const auto t = testing::look_at_wall(dist(r), yaw(r) * M_PI / 180.0, 0.0);
          const auto obs = testing::observe(map, *cam, t, noise, r);
          const PoseResult p = solve_pose(map, *cam, Eigen::Isometry3d::Identity(), obs, method, PoseSettings{});
          if (!p.has_pose()) continue;
          cam_err.push_back(1e3 * (p.T_world_camera.translation() - t.translation()).norm());
          wall_err.push_back(1e3 * testing::wall_transfer_error_m(p.T_world_camera, t, *cam));
        }
        char name[64];
        std::snprintf(name, sizeof name, "f=%.0f px, corner noise %.1f px (mm)", cam->K(0, 0), noise);
        std::printf("%-44s %-10s %9.3f %9.3f %9.3f %9.3f\n", name, to_string(method), percentile(cam_err, 0.5),
                    percentile(cam_err, 0.95), percentile(wall_err, 0.5), percentile(wall_err, 0.95));
        char row_name[64];
        std::snprintf(row_name, sizeof row_name, "f = %.0f px, %.1f px", cam->K(0, 0), noise);
        accuracy.row({row_name, to_string(method), percentile(cam_err, 0.5), percentile(cam_err, 0.95),
                      percentile(wall_err, 0.5), percentile(wall_err, 0.95)});
      }
    }
  }
  return report.write(json) ? 0 : 1;
}
