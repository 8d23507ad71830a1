// SPDX-License-Identifier: Apache-2.0
// The latency calibration on the simulated rig: sim_rig (lock-step, still poses of
// params/sim_rig_calibrate.yaml, 16 ms exposure in 8 sub-frames,
// 4 ms transfer, 2 ms processing, 15 ms display lag, projector refresh not locked to the 30 Hz
// camera) and latency_calibration composed in-process with params/sim_latency.yaml. The latency
// the node measures runs from its clock at the publish (the sim's /clock at the frame's delivery)
// to the first photon; the sim models it as processing_delay_s + the refresh wait + display_lag_s,
// and ground_truth/projector/shown gives each frame's modelled publish and shown_from.
#include <gtest/gtest.h>

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <mutex>

#include <mpar/msgs/mpar_msgs/ProjectorShown.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

#include "../../components/latency_calibration/src/node/latency_calibration_component.hpp"

using namespace mpar;
using namespace std::chrono_literals;

namespace {

const bool kShareDirSet = [] { return setenv("MPAR_SHARE_DIR", MPAR_SHARE_DIR, 1) == 0; }();
const std::string kParams = MPAR_PARAMS_DIR;

struct SimCase {
  double refresh_hz;
  double lag_s;
  double processing_s;
};

void run_case(const SimCase& c) {
  ASSERT_TRUE(kShareDirSet);
  const std::string ns =
      "/sim_latency_test_" + std::to_string(::getpid()) + "_" + std::to_string(static_cast<int>(c.refresh_hz * 10));
  const std::string output = ::testing::TempDir() + "sim_latency_" + std::to_string(::getpid()) + ".yaml";
  rt::NodeOptions so;
  so.name = "sim_rig";
  so.namespace_ = ns;
  so.parameter_files = {kParams + "/sim_latency.yaml"};
  so.parameter_overrides = {{"projector_refresh_hz", std::to_string(c.refresh_hz)},
                            {"display_lag_s", std::to_string(c.lag_s)},
                            {"processing_delay_s", std::to_string(c.processing_s)}};
  auto sim = rt::make_component("mpar::sim_rig::SimRigComponent", so);
  rt::NodeOptions lo;
  lo.name = "latency_calibration";
  lo.namespace_ = ns;
  lo.parameter_files = {kParams + "/sim_latency.yaml"};
  lo.parameter_overrides = {{"output_file", output}, {"shutdown_when_done", "false"}};
  auto node = std::make_shared<latency_calibration::LatencyCalibrationComponent>(lo);
  rt::NodeOptions po;
  po.name = "probe";
  po.namespace_ = ns;
  auto probe = std::make_shared<rt::Node>(po);
  std::mutex mutex;
  std::vector<double> modelled_s;  // shown_from - (published - processing): what the node's clock sees
  auto shown_sub = probe->create_subscription<mpar_msgs::msg::ProjectorShown>(
      "ground_truth/projector/shown", rt::QoS().keep_last(50),
      [&](const std::shared_ptr<const mpar_msgs::msg::ProjectorShown>& m) {
        const double from = rt::Time::from_msg(m->shown_from()).seconds();
        const double published = rt::Time::from_msg(m->published()).seconds();
        std::lock_guard<std::mutex> lock(mutex);
        modelled_s.push_back(from - published + c.processing_s);
      });
  rt::Executor executor(2);
  executor.add_node(probe);
  executor.add_node(sim);
  executor.add_node(node);
  executor.start();
  ASSERT_TRUE(node->wait_finished(500s));
  executor.stop();
  const latency_calibration::LatencyResult r = node->result();
  std::vector<double> truth;
  {
    std::lock_guard<std::mutex> lock(mutex);
    truth = modelled_s;
  }
  ASSERT_FALSE(truth.empty());
  double mean = 0.0;
  for (double t : truth) mean += t;
  mean /= static_cast<double>(truth.size());
  const auto [lo_it, hi_it] = std::minmax_element(truth.begin(), truth.end());
  std::printf(
      "refresh %.1f Hz lag %.1f ms processing %.1f ms: %s %.3f ms (sample mean %.3f, std %.2f, min %.2f, max %.2f), "
      "refresh %.4f ms, lag %.3f ms, %d used / %d seen / %d; modelled over %zu frames: mean %.3f, %.3f .. %.3f ms; "
      "dark %.1f bright %.1f grey\n",
      c.refresh_hz, c.lag_s * 1e3, c.processing_s * 1e3, r.outcome.to_string().c_str(), r.publish_to_photon_s * 1e3,
      r.sample_mean_s * 1e3, r.std_s * 1e3, r.min_s * 1e3, r.max_s * 1e3, r.refresh_period_s * 1e3,
      r.display_lag_s * 1e3, r.flips_used, r.flips_seen, r.flips_published, truth.size(), mean * 1e3, *lo_it * 1e3,
      *hi_it * 1e3, r.dark_grey, r.bright_grey);
  for (const auto& f : r.flips) {
    std::printf("  flip at %.4f s: seen %d sub-frame %d consistent %d latency %.2f ms [%.2f, %.2f]\n",
                f.flip.published_s, f.seen, f.sub_frame, f.consistent, f.latency_s * 1e3,
                (f.onset_min_s - f.flip.published_s) * 1e3, (f.onset_max_s - f.flip.published_s) * 1e3);
  }
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  EXPECT_TRUE(r.sub_frame);
  const double refresh_s = 1.0 / c.refresh_hz;
  if (*hi_it - *lo_it > 1e-3) {
    // Publishes sweep the refresh phase: the mean over uniform phase is processing + lag + period / 2.
    // Target 2 ms; measured 25.550 ms for 25.475 (the sub-frame latencies' mean alone: 22.29 ms, the
    // onsets in the exposure gaps are the late ones), refresh 16.9494 ms for 16.9492.
    EXPECT_NEAR(r.publish_to_photon_s, c.processing_s + c.lag_s + 0.5 * refresh_s, 2e-3);
    EXPECT_NEAR(r.refresh_period_s, refresh_s, 0.01e-3);
  } else {
    // Locked: every frame has the same latency. Target 2 ms; measured 19.329 ms for 19.667 (the
    // 8 sub-frames time an onset to a 2 ms step).
    EXPECT_NEAR(r.publish_to_photon_s, mean, 2e-3);
  }
  std::remove(output.c_str());
}

TEST(SimLatency, RefreshNotLockedToTheCamera) { run_case({59.0, 0.015, 0.002}); }

TEST(SimLatency, RefreshLockedToTheCamera) { run_case({60.0, 0.015, 0.002}); }

}  // namespace
