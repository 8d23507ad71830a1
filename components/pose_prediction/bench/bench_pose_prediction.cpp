// SPDX-License-Identifier: Apache-2.0
// The pose predictor's cost (predict() on the odometry and the vision-only path, add_*) and its
// accuracy on the known motions of the tests against the two tuning knobs that matter
// (accel_noise_mps2 for vision only, odometry_drift_m with odometry).
// Usage: bench_pose_prediction [--json FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mpar/bench/json_report.hpp>
#include <string>
#include <vector>

#include "../test/motion.hpp"
#include "mpar/pose_prediction/pose_predictor.hpp"

namespace pp = mpar::pose_prediction;

namespace {

struct Cost {
  double median_us, p95_us;
};

/// Cost of `fn` per call, from `n` timed calls.
template <class F>
Cost time_calls(int n, F&& fn) {
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn(i);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  return {pp::test::percentile(us, 0.5), pp::test::percentile(us, 0.95)};
}

/// A predictor fed 1 s of a lateral motion at 0.5 m/s (camera = base), with or without odometry.
pp::PosePredictor fed(bool odometry) {
  pp::PosePredictor p{pp::PredictorSettings{}};
  for (int ms = 0; ms <= 1000; ++ms) {
    const double t = ms * 1e-3;
    const Eigen::Isometry3d T(Eigen::Translation3d(0.5 * t, 0.0, 1.0));
    if (odometry && ms % 10 == 0) {
      pp::OdometrySample o;
      o.stamp_s = t;
      o.T_odom_base = T;
      o.linear_base_mps = Eigen::Vector3d(0.5, 0, 0);
      p.add_odometry(o, t);
    }
    if (ms >= 40 && (ms - 40) % 33 == 0) {
      pp::VisionSample v;
      v.stamp_s = (ms - 40) * 1e-3;
      v.T_world_camera = Eigen::Isometry3d(Eigen::Translation3d(0.5 * v.stamp_s, 0.0, 1.0));
      p.add_vision(v, t);
    }
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string json = mpar::bench::take_json_flag(argc, argv);
  if (argc != 1) {
    std::fprintf(stderr, "usage: %s [--json FILE]\n", argv[0]);
    return 2;
  }
  mpar::bench::JsonReport report("bench_pose_prediction",
                                 "pose predictor: cost per call and accuracy at the photon time on known motions");
  const int n = 20000;
  report.setting("timed_calls", n);

  auto& cost = report.table("cost per call", {"call", "median us", "p95 us"});
  const pp::PosePredictor with_odometry = fed(true);
  const pp::PosePredictor vision_only = fed(false);
  volatile double sink = 0.0;
  const Cost c_odo = time_calls(n, [&](int i) {
    sink = sink + with_odometry.predict(1.0 + 0.05 + 1e-6 * (i % 100), 1.0).T_world_camera.translation().x();
  });
  const Cost c_vis = time_calls(n, [&](int i) {
    sink = sink + vision_only.predict(1.0 + 0.05 + 1e-6 * (i % 100), 1.0).T_world_camera.translation().x();
  });
  cost.row({"predict, odometry path", c_odo.median_us, c_odo.p95_us});
  cost.row({"predict, vision only", c_vis.median_us, c_vis.p95_us});
  {
    pp::PosePredictor p = fed(true);
    const Cost c = time_calls(n, [&](int i) {
      pp::OdometrySample o;
      o.stamp_s = 1.0 + 0.01 * (i + 1);
      o.T_odom_base = Eigen::Isometry3d(Eigen::Translation3d(0.5 * o.stamp_s, 0.0, 1.0));
      o.linear_base_mps = Eigen::Vector3d(0.5, 0, 0);
      p.add_odometry(o, o.stamp_s);
    });
    cost.row({"add_odometry", c.median_us, c.p95_us});
    const Cost v = time_calls(n / 4, [&](int i) {
      pp::VisionSample s;
      s.stamp_s = 1.0 + 0.01 * (i + 1) - 0.04;  // covered by the odometry above: fused at once
      s.T_world_camera = Eigen::Isometry3d(Eigen::Translation3d(0.5 * s.stamp_s, 0.0, 1.0));
      p.add_vision(s, s.stamp_s + 0.04);
    });
    cost.row({"add_vision (both estimators)", v.median_us, v.p95_us});
  }
  report.target("predict median, odometry path", c_odo.median_us, "<=", 100.0, "us");

  auto& sweep = report.table("position error at the photon time (50 ms ahead, vision 40 ms late)",
                             {"motion", "path", "accel_noise_mps2", "angular_accel_noise_deg_s2", "odometry_drift_m",
                              "median mm", "p95 mm", "max mm"});
  const std::vector<std::pair<const char*, pp::test::Motion>> motions = {
      {"lateral 0.5 m/s", pp::test::Motion::lateral},
      {"turning 20 deg/s", pp::test::Motion::turning},
      {"stop-and-go 1 m/s^2", pp::test::Motion::stop_and_go}};
  for (const auto& [name, motion] : motions) {
    for (const auto& [q, qa] : std::vector<std::pair<double, double>>{
             {0.05, 20.0}, {0.1, 20.0}, {0.3, 20.0}, {1.0, 20.0}, {0.1, 5.0}, {0.1, 60.0}}) {
      pp::test::RunConfig c;
      c.motion = motion;
      c.odometry = c.imu = false;
      pp::PredictorSettings s;
      s.accel_noise_mps2 = q;
      s.angular_accel_noise_deg_s2 = qa;
      const auto r = pp::test::run(c, s);
      sweep.row({name, "vision", q, qa, s.odometry_drift_m, pp::test::percentile(r.error_mm, 0.5),
                 pp::test::percentile(r.error_mm, 0.95), pp::test::percentile(r.error_mm, 1.0)});
    }
    for (double drift : {0.0005, 0.002, 0.005, 0.02}) {
      pp::test::RunConfig c;
      c.motion = motion;
      pp::PredictorSettings s;
      s.odometry_drift_m = drift;
      const auto r = pp::test::run(c, s);
      sweep.row({name, "odometry", s.accel_noise_mps2, s.angular_accel_noise_deg_s2, drift,
                 pp::test::percentile(r.error_mm, 0.5), pp::test::percentile(r.error_mm, 0.95),
                 pp::test::percentile(r.error_mm, 1.0)});
    }
  }
  auto& imu = report.table("IMU rate for the extrapolation (odometry path)",
                           {"motion", "use_imu", "median mm", "p95 mm", "max mm"});
  for (const auto& [name, motion] : motions) {
    for (bool use_imu : {false, true}) {
      pp::test::RunConfig c;
      c.motion = motion;
      pp::PredictorSettings s;
      s.use_imu = use_imu;
      const auto r = pp::test::run(c, s);
      imu.row({name, use_imu, pp::test::percentile(r.error_mm, 0.5), pp::test::percentile(r.error_mm, 0.95),
               pp::test::percentile(r.error_mm, 1.0)});
    }
  }
  std::printf("%s", report.to_json().c_str());
  return report.write(json) ? 0 : 1;
}
