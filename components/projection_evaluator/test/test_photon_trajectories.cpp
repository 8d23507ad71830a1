// SPDX-License-Identifier: Apache-2.0
// The photon-time scoring on the shipped motion trajectories (params/sim_rig_motion.yaml on the
// planar wall, params/sim_rig_corner_motion.yaml in the corner) with the true poses of the
// simulator's core, no pipeline: every 60 Hz refresh shows one frame, made either for the true
// pose at the middle of its interval (what a perfect predictor achieves: the floor of the
// measure) or for the true pose 50 ms before it (no prediction behind a 50 ms latency). The
// figures are printed; the asserted ones are the physics: the minimum smear is speed / refresh,
// the perfect frame's mean error is ~0, the late one's is about speed x latency.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <mpar/bim_model/bim_model_file.hpp>
#include <mpar/projection_evaluator/photon_evaluator.hpp>
#include <mpar/projection_planar/content.hpp>
#include <mpar/sim_rig/sim_rig.hpp>

using namespace mpar;
using namespace mpar::projection_evaluator;

namespace {

constexpr double kRefresh_hz = 60.0;
constexpr double kLatency_s = 0.050;
constexpr int kSamples = 9;

std::string param(const std::string& file) { return std::string(MPAR_PARAMS_DIR) + "/" + file; }

struct Run {
  std::vector<PhotonRow> exact, late;
  std::vector<PhotonFrameResult> exact_frames, late_frames;  ///< without their points
};

void keep(std::vector<PhotonFrameResult> results, std::vector<PhotonFrameResult>& into) {
  for (auto& r : results) {
    r.points.clear();
    into.push_back(std::move(r));
  }
}

const PhotonRow* row(const std::vector<PhotonRow>& rows, const std::string& phase) {
  for (const auto& r : rows) {
    if (r.phase == phase) return &r;
  }
  return nullptr;
}

Run run(const std::string& scene_file, const std::string& rig_file, const std::vector<Eigen::Vector3d>& planned) {
  sim_rig::SimRigOptions options;
  options.render_depth = false;
  const auto sim = sim_rig::SimRig::from_files(param(scene_file), param(rig_file), options);
  const auto T_world_projector = [&](double t_s) {
    Eigen::Isometry3d T_wc, T_wd, T_wp;
    sim->true_poses(t_s, T_wc, T_wd, T_wp);
    return T_wp;
  };
  PhotonEvaluator exact(PhotonSettings{}, sim_rig::RayCaster(sim->scene()), planned);
  PhotonEvaluator late(PhotonSettings{}, sim_rig::RayCaster(sim->scene()), planned);
  const render::PinholeIntrinsics K = sim->true_projector_intrinsics(0.0);
  exact.set_given_intrinsics(K);
  late.set_given_intrinsics(K);
  const double T_s = 1.0 / kRefresh_hz;
  Run out;
  const int frames = static_cast<int>(sim->trajectory().duration_s() * kRefresh_hz);
  for (int k = 0; k < frames; ++k) {
    ShownFrame f;
    f.stamp_ns = k;
    f.shown_from_s = k * T_s;
    f.shown_until_s = (k + 1) * T_s;
    f.phase = sim->trajectory().phase(f.shown_from_s);
    f.K_true = sim->true_projector_intrinsics(f.shown_from_s + T_s / 2);
    for (int i = 0; i < kSamples; ++i) {
      const double t = f.shown_from_s + T_s * i / (kSamples - 1);
      f.sample_times_s.push_back(t);
      f.T_world_projector_true.push_back(T_world_projector(t));
    }
    FrameTiming timing;
    timing.stamp_ns = k;
    timing.photon_time_s = f.shown_from_s + T_s / 2;
    timing.T_world_projector_used = T_world_projector(timing.photon_time_s);
    exact.add_shown(f);
    exact.add_timing(timing);
    timing.T_world_projector_used = T_world_projector(timing.photon_time_s - kLatency_s);
    timing.prediction_horizon_s = kLatency_s;
    late.add_shown(f);
    late.add_timing(timing);
    keep(exact.evaluate_ready(), out.exact_frames);
    keep(late.evaluate_ready(), out.late_frames);
  }
  std::printf("%s, %s: made for the mid-interval true pose%s", scene_file.c_str(), rig_file.c_str(),
              exact.report().c_str());
  std::printf("%s, %s: made for the true pose %.0f ms earlier%s", scene_file.c_str(), rig_file.c_str(),
              1e3 * kLatency_s, late.report().c_str());
  out.exact = exact.rows();
  out.late = late.rows();
  return out;
}

// `planar`: every planned point is on a wall parallel to the lateral motion.
void expect_physics(const Run& r, bool planar) {
  for (const char* phase : {"lateral_0.25", "lateral_0.5", "turn_20", "stop_and_go"}) {
    const PhotonRow* e = row(r.exact, phase);
    const PhotonRow* l = row(r.late, phase);
    ASSERT_NE(e, nullptr) << phase;
    ASSERT_NE(l, nullptr) << phase;
    EXPECT_GT(e->measured_frames, 300u) << phase;
    // The same motion, the same sweep whatever the frame was made for.
    EXPECT_NEAR(e->min_smear_m[0], l->min_smear_m[0], 0.02 * e->min_smear_m[0]) << phase;
    // A frame shown for exactly one refresh smears by its 60 Hz minimum.
    EXPECT_NEAR(e->smear_median_m, e->min_smear_m[0], 1e-3 * e->min_smear_m[0]) << phase;
    EXPECT_NEAR(e->min_smear_m[1], e->min_smear_m[0] / 2, 1e-9) << phase;
    EXPECT_NEAR(e->min_smear_m[2], e->min_smear_m[0] / 4, 1e-9) << phase;
  }
  // The perfect frame: what is left is the non-linearity of the motion within 16.7 ms (measured
  // medians <= 0.01 mm, p95 <= 0.06 mm in both scenes).
  for (const auto& e : r.exact) {
    EXPECT_LT(e.median_m, 3e-5) << e.phase;
    EXPECT_LT(e.p95_m, 2e-4) << e.phase;
  }
  if (!planar) return;  // on the corner's side wall and floor the content slides faster than the base
  // Lateral, cruising at the set speed (the strokes ramp at 1 m/s^2, so a phase's median frame
  // is slower: 0.358 m/s in lateral_0.5): the content sweeps at the base's speed along the wall,
  // so the 60 Hz minimum is speed / 60 (4.17 and 8.33 mm); 50 ms late it is speed x 50 ms behind
  // once the 50 ms before were cruising too.
  for (const double speed_mps : {0.25, 0.5}) {
    const std::string phase = speed_mps < 0.3 ? "lateral_0.25" : "lateral_0.5";
    std::size_t cruising = 0, late_cruising = 0;
    for (std::size_t k = 0; k < r.exact_frames.size(); ++k) {
      const PhotonFrameResult& e = r.exact_frames[k];
      if (e.phase != phase || !e.outcome.ok() || std::abs(e.speed_mps - speed_mps) > 1e-9) continue;
      ++cruising;
      EXPECT_NEAR(e.min_smear_m[0], speed_mps / kRefresh_hz, 1e-6 * speed_mps) << phase << " frame " << k;
      const double lag_s = 1.0 / kRefresh_hz + kLatency_s;  // speed constant since then
      const double since_s = e.shown_from_s - lag_s;
      const PhotonFrameResult& before = r.exact_frames[static_cast<std::size_t>(std::max(0.0, since_s) * kRefresh_hz)];
      if (since_s < 0 || std::abs(before.speed_mps - speed_mps) > 1e-9) continue;
      ++late_cruising;
      EXPECT_NEAR(r.late_frames[k].median_m, speed_mps * kLatency_s, 1e-6) << phase << " frame " << k;
    }
    EXPECT_GT(cruising, 60u) << phase;
    EXPECT_GT(late_cruising, 30u) << phase;
  }
}

}  // namespace

TEST(PhotonTrajectories, PlanarWall) {
  std::vector<Eigen::Vector3d> planned;
  for (const auto& item : projection_planar::load_content(param("content_planar.yaml")).items) {
    for (const auto& c : item.corners_world_m) planned.push_back(c);
  }
  expect_physics(run("scene_planar_wall.yaml", "sim_rig_motion.yaml", planned), true);
}

TEST(PhotonTrajectories, Corner) {
  std::vector<Eigen::Vector3d> planned;
  for (const auto& p : bim::load_bim_model_file(param("bim_corner.yaml")).planned.points) {
    planned.push_back(p.position_m);
  }
  expect_physics(run("scene_corner.yaml", "sim_rig_corner_motion.yaml", planned), false);
}
