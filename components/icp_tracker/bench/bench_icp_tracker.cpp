// SPDX-License-Identifier: Apache-2.0
// Tracking-step, initialisation and baseline timings on simulated 640×576 depth frames of the
// corner scene (Kinect-like noise), all in one run. Prints a table; see README "Performance".
// Usage: bench_icp_tracker [frames=300] [baseline_runs=3] [--json FILE]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mpar/bench/json_report.hpp>
#include <mpar/icp_tracker/icp_tracker.hpp>
#include <string>
#include <vector>

#include "../test/test_support.hpp"

namespace {

using namespace mpar;

struct Stats {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double q(double p) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const std::size_t i = std::min(
        v.size() - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - (p > 0 ? 1 : 0));
    return v[i];
  }
  double median() { return q(0.5); }
  double max() { return q(1.0); }
};

// Thread CPU time: with other jobs on the 2 cores, wall time includes time spent preempted.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double dms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  const int n_frames = argc > 1 ? std::atoi(argv[1]) : 300;
  const int n_baseline = argc > 2 ? std::atoi(argv[2]) : 3;
  const sim_rig::SceneDescription scene = sim_rig::load_scene(icp::test::params_file("scene_corner.yaml"));
  const auto t_model = std::chrono::steady_clock::now();
  const icp::test::ModelCloud model = icp::test::sample_scene(scene, 0.006);
  std::printf("model: %zu points sampled in %.0f ms\n", model.points.size(), dms(t_model));

  // 30 fps, smooth motion around the corner view: ±15 cm, ±5°, periods 2.5–6 s.
  const double dt = 1.0 / 30.0;
  std::vector<Eigen::Isometry3d> views;
  for (int i = 0; i < n_frames; ++i) {
    const double t = i * dt;
    Eigen::Isometry3d T =
        icp::test::corner_view(0.15 * std::sin(2.0 * M_PI * t / 4.0), 0.10 * std::sin(2.0 * M_PI * t / 6.0),
                               0.08 * std::sin(2.0 * M_PI * t / 2.5));
    T.linear() =
        T.linear() *
        Eigen::AngleAxisd(0.087 * std::sin(2.0 * M_PI * t / 5.0), Eigen::Vector3d::UnitY()).toRotationMatrix() *
        Eigen::AngleAxisd(0.05 * std::sin(2.0 * M_PI * t / 3.0), Eigen::Vector3d::UnitX()).toRotationMatrix();
    views.push_back(T);
  }
  sim_rig::RigDescription rig = sim_rig::load_rig(icp::test::params_file("sim_rig.yaml"));
  rig.trajectory.type = sim_rig::TrajectoryType::fixed;
  rig.trajectory.anchor = sim_rig::TrajectoryAnchor::camera;
  rig.trajectory.loop = false;
  rig.trajectory.fixed.T_world_anchor = views;
  rig.trajectory.fixed.dwell_s = 1.0;
  sim_rig::SimRig sim(scene, rig);

  icp::IcpSettings settings;
  icp::IcpTracker tracker(settings);
  const auto t_target = std::chrono::steady_clock::now();
  tracker.set_target(model.points, model.normals);
  const double target_ms = dms(t_target);
  icp::IcpRegistration init_only(settings.initialisation);
  init_only.set_target(model.points, model.normals);
  icp::IcpSettings flann_settings = settings;
  flann_settings.tracking.neighbour_search = icp::NeighbourSearch::pcl_kdtree_flann;
  icp::IcpRegistration flann(flann_settings.tracking);
  flann.set_target(model.points, model.normals);

  Stats step_cpu, init_cpu, base_cpu, step, prepare, solve, iters, err_t, err_r, init, init_err, flann_step, base,
      base_it, base_err, points;
  int lost = 0, valid_points_min = 1 << 30;
  std::mt19937 rng(11);
  for (int i = 0; i < n_frames; ++i) {
    const sim_rig::SimFrame f = sim.step(static_cast<double>(i) + 0.5);
    const std::vector<Eigen::Vector3f> pts = icp::test::to_points(f.depth_points_xyz);
    int valid = 0;
    for (const auto& p : pts) valid += p.allFinite() ? 1 : 0;
    valid_points_min = std::min(valid_points_min, valid);
    const Eigen::Isometry3d tag = icp::test::perturbed(f.T_world_depth, 0.01, 1.0, 1000 + i);
    const bool give_tag = tracker.state() != icp::TrackState::tracking;
    const double c0 = cpu_ms();
    const icp::TrackResult r = tracker.update(i * dt, pts, give_tag ? std::optional(tag) : std::nullopt);
    const double c_step = cpu_ms() - c0;
    if (!r.outcome.ok()) {
      ++lost;
      std::printf("frame %d: %s\n", i, r.outcome.to_string().c_str());
    }
    if (r.action == icp::TrackAction::tracked) {
      step.add(r.time_ms);
      step_cpu.add(c_step);
      prepare.add(r.icp.timings.prepare_ms);
      solve.add(r.icp.timings.solve_ms);
      iters.add(r.icp.iterations);
      points.add(r.icp.source_points_used);
      if (r.outcome.ok()) {
        err_t.add(icp::translation_distance_m(r.T_world_depth, f.T_world_depth) * 1e3);
        err_r.add(icp::rotation_angle_deg(r.T_world_depth, f.T_world_depth));
      }
      if (i % 10 == 5) flann_step.add(flann.align(pts, r.T_world_depth_guess).timings.total_ms);
      if (base.v.size() < static_cast<std::size_t>(n_baseline) && i % 50 == 25) {
        const double cb = cpu_ms();
        const icp::IcpResult b = icp::full_cloud_icp_baseline(pts, model.points, r.T_world_depth_guess);
        base_cpu.add(cpu_ms() - cb);
        base.add(b.timings.solve_ms);
        base_it.add(b.iterations);
        base_err.add(icp::translation_distance_m(b.T_world_depth, f.T_world_depth) * 1e3);
      }
    }
    if (i % 15 == 7) {  // initialisation from a tag pose, same frame
      const double ci = cpu_ms();
      const icp::IcpResult ri = init_only.align(pts, tag);
      init_cpu.add(cpu_ms() - ci);
      init.add(ri.timings.total_ms);
      init_err.add(icp::translation_distance_m(ri.T_world_depth, f.T_world_depth) * 1e3);
    }
  }
  const double track_median = step.median();
  const double base_median = base.median();
  std::printf("\nICP tracker benchmark: %d frames 640x576 (min %d valid points), corner scene, Kinect-like noise\n",
              n_frames, valid_points_min);
  std::printf("target: %zu model points, set_target %.0f ms; tracking: %d source points (voxel %.3f m)\n",
              model.points.size(), target_ms, static_cast<int>(points.median()), settings.tracking.voxel_leaf_m);
  std::printf("| %-46s | %-13s | %-13s | %-13s |\n", "measurement", "median", "p99", "max");
  std::printf("|%s|%s|%s|%s|\n", std::string(48, '-').c_str(), std::string(15, '-').c_str(),
              std::string(15, '-').c_str(), std::string(15, '-').c_str());
  mpar::bench::JsonReport report(
      "bench_icp_tracker",
      "ICP tracking step, initialisation and full-cloud PCL baseline on simulated 640x576 depth frames of "
      "the corner scene (moving camera, Kinect-like noise)");
  report.setting("frames", n_frames);
  report.setting("baseline_runs", n_baseline);
  report.setting("model_points", model.points.size());
  report.setting("set_target_ms", target_ms);
  report.setting("tracking_source_points", points.median());
  report.setting("min_valid_points", valid_points_min);
  auto& table = report.table("ICP tracker", {"measurement", "unit", "median", "p99", "max", "n"});
  const auto row = [&table](const char* name, Stats& s, const char* unit) {
    std::printf("| %-46s | %9.2f %-3s | %9.2f %-3s | %9.2f %-3s |\n", name, s.median(), unit, s.q(0.99), unit, s.max(),
                unit);
    table.row({name, unit, s.median(), s.q(0.99), s.max(), s.v.size()});
  };
  row("tracking step (update, n = tracked frames)", step, "ms");
  row("  same, thread CPU time", step_cpu, "ms");
  row("  of which source preparation", prepare, "ms");
  row("  of which ICP solve + quality", solve, "ms");
  row("  iterations", iters, "");
  row("tracking error translation", err_t, "mm");
  row("tracking error rotation", err_r, "deg");
  row("initialisation from tag pose (1 cm, 1 deg off)", init, "ms");
  row("  same, thread CPU time", init_cpu, "ms");
  row("  initialisation error translation", init_err, "mm");
  row("tracking step with PCL KdTreeFLANN search", flann_step, "ms");
  row("full-cloud PCL ICP baseline (align only)", base, "ms");
  row("  same, thread CPU time (incl. fitness pass)", base_cpu, "ms");
  row("  baseline iterations", base_it, "");
  row("  baseline error translation", base_err, "mm");
  std::printf("tracked frames %zu, lost/invalid frames %d, initialisations %zu, baseline runs %zu\n", step.v.size(),
              lost, init.v.size(), base.v.size());
  std::printf("ratio baseline / tracking step (medians): %.0f x wall, %.0f x CPU\n", base_median / track_median,
              base_cpu.median() / step_cpu.median());
  report.setting("tracked_frames", step.v.size());
  report.setting("lost_frames", lost);
  report.setting("ratio_baseline_over_step_wall", base_median / track_median);
  report.setting("ratio_baseline_over_step_cpu", base_cpu.median() / step_cpu.median());
  report.target("tracking step median (wall)", track_median, "<=", 20.0, "ms");
  report.target("tracking step p99 (wall)", step.q(0.99), "<=", 40.0, "ms");
  report.target("initialisation from a tag pose, max (wall)", init.max(), "<=", 150.0, "ms");
  return report.write(json) ? 0 : 1;
}
