// SPDX-License-Identifier: Apache-2.0
// The estimator against the exposure model of exposure_model.hpp (not the simulator): the latency
// (display lag + mean refresh wait) recovered within 2 ms for several lags and exposures, frame-period
// resolution without the exposure, and the negative controls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "exposure_model.hpp"

namespace mpar::latency_calibration {
namespace {

using test::ModelRig;
using test::ModelRun;
using test::run_model;

LatencySettings settings_for(double exposure_s, int flips) {
  LatencySettings s;
  s.camera_exposure_s = exposure_s;
  s.flips = flips;
  return s;
}

struct Case {
  double lag_s;
  double exposure_s;
  int flips;
};

class RecoversLatency : public ::testing::TestWithParam<Case> {};

TEST_P(RecoversLatency, WithinTwoMilliseconds) {
  const Case c = GetParam();
  ModelRig rig;
  rig.lag_s = c.lag_s;
  rig.exposure_s = c.exposure_s;
  const LatencySettings s = settings_for(c.exposure_s, c.flips);
  const ModelRun run = run_model(rig, s);
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  ASSERT_EQ(r.outcome.code, Code::ok) << r.outcome.to_string();
  EXPECT_TRUE(r.sub_frame);
  // The modelled publish -> photon mean over uniform refresh phase: lag + half a refresh period.
  const double refresh_s = 1.0 / rig.refresh_hz;
  const double expected_s = rig.lag_s + 0.5 * refresh_s;
  std::printf(
      "lag %.1f ms exposure %.0f ms: %.3f ms (expected %.3f, sample mean %.3f, run mean %.3f), lag %.3f ms, "
      "refresh %.4f ms, std %.2f ms, %d used / %d seen / %d flips, resolution %.3f ms\n",
      c.lag_s * 1e3, c.exposure_s * 1e3, r.publish_to_photon_s * 1e3, expected_s * 1e3, r.sample_mean_s * 1e3,
      run.mean_latency_s * 1e3, r.display_lag_s * 1e3, r.refresh_period_s * 1e3, r.std_s * 1e3, r.flips_used,
      r.flips_seen, r.flips_published, r.resolution_s * 1e3);
  if (!r.refresh_note.empty()) std::printf("  refresh: %s\n", r.refresh_note.c_str());
  // The target (issue 15) is 2 ms; measured within 0.43 ms for both (the sample mean alone: 1.4 ms).
  EXPECT_NEAR(r.publish_to_photon_s, expected_s, 2e-3);
  EXPECT_NEAR(r.display_lag_s, rig.lag_s, 2e-3);
  // Refresh period from the onsets' lattice: measured within 0.0015 ms of 16.667 ms.
  EXPECT_NEAR(r.refresh_period_s, refresh_s, 0.01e-3);
  // Latencies spread over one refresh period.
  EXPECT_GT(r.max_s - r.min_s, 0.7 * refresh_s);
  EXPECT_LT(r.max_s - r.min_s, refresh_s + 1e-3);
  EXPECT_EQ(r.flips_published, c.flips);
  EXPECT_EQ(r.flips_seen, c.flips);
  EXPECT_NEAR(r.dark_grey, rig.dark_grey, 1.0);
  EXPECT_NEAR(r.bright_grey, rig.bright_grey, 1.0);
}

// A 5 ms exposure covers 15 % of the 33 ms frame period: about one flip in eight lands inside one,
// so the run needs more flips for the same count of sub-frame onsets.
INSTANTIATE_TEST_SUITE_P(LagsAndExposures, RecoversLatency,
                         ::testing::Values(Case{0.008, 0.016, 40}, Case{0.025, 0.016, 40}, Case{0.041, 0.016, 40},
                                           Case{0.008, 0.005, 120}, Case{0.025, 0.005, 120}, Case{0.041, 0.005, 120}));

TEST(LatencyEstimator, UnknownExposureBoundsByFrames) {
  for (const double lag_s : {0.008, 0.025, 0.041}) {
    ModelRig rig;
    rig.lag_s = lag_s;
    const LatencySettings s = settings_for(0.0, 40);  // the camera's 16 ms exposure is not told
    const ModelRun run = run_model(rig, s);
    const LatencyResult r = estimate_latency(run.frames, run.flips, s);
    ASSERT_EQ(r.outcome.code, Code::degraded) << r.outcome.to_string();
    EXPECT_FALSE(r.sub_frame);
    EXPECT_TRUE(std::isnan(r.refresh_period_s));
    EXPECT_FALSE(r.refresh_note.empty());
    const double expected_s = rig.lag_s + 0.5 / rig.refresh_hz;
    std::printf("exposure unknown, lag %.0f ms: %.3f ms (expected %.3f), resolution %.2f ms\n", lag_s * 1e3,
                r.publish_to_photon_s * 1e3, expected_s * 1e3, r.resolution_s * 1e3);
    // Within a frame period (the bound of this mode); measured 3.4 ms at most.
    EXPECT_NEAR(r.publish_to_photon_s, expected_s, rig.camera_period_s);
    // Half the frame period bounds each flip.
    EXPECT_LE(r.resolution_s, 0.5 * rig.camera_period_s + 1e-9);
  }
}

TEST(LatencyEstimator, TooFewOnsetsInsideShortExposuresIsFramePeriodResolution) {
  ModelRig rig;
  rig.exposure_s = 0.005;
  LatencySettings s = settings_for(0.005, 12);
  s.min_flips_used = 8;
  const ModelRun run = run_model(rig, s);
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  EXPECT_EQ(r.outcome.code, Code::degraded) << r.outcome.to_string();
  EXPECT_FALSE(r.sub_frame);
}

TEST(LatencyEstimator, NoContrastFails) {
  ModelRig rig;
  rig.bright_grey = rig.dark_grey + 4.0;  // a projector too weak against the ambient
  const LatencySettings s = settings_for(0.016, 20);
  const ModelRun run = run_model(rig, s);
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
  EXPECT_NE(r.outcome.detail.find("min_contrast_grey"), std::string::npos);
}

TEST(LatencyEstimator, ProjectorThatNeverChangesFails) {
  ModelRig rig;
  rig.projector_stuck_after = 0;
  const LatencySettings s = settings_for(0.016, 20);
  const ModelRun run = run_model(rig, s);
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
  EXPECT_NE(r.outcome.detail.find("min_contrast_grey"), std::string::npos);
}

TEST(LatencyEstimator, CameraThatNeverSeesTheProjectorFails) {
  ModelRig rig;
  rig.camera_blind = true;
  const LatencySettings s = settings_for(0.016, 20);
  const ModelRun run = run_model(rig, s);
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
}

TEST(LatencyEstimator, ProjectorThatStopsChangingHasTooFewFlips) {
  ModelRig rig;
  rig.projector_stuck_after = 3;  // three flips shown, then it hangs
  const LatencySettings s = settings_for(0.016, 20);
  const ModelRun run = run_model(rig, s);
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  EXPECT_EQ(r.outcome.code, Code::insufficient_data) << r.outcome.to_string();
  EXPECT_EQ(r.flips_seen, 3);
  EXPECT_EQ(r.flips_published, 20);
}

TEST(LatencyEstimator, NoFlipPublishedFails) {
  ModelRig rig;
  const LatencySettings s = settings_for(0.016, 20);
  ModelRun run = run_model(rig, s);
  run.flips.resize(1);  // the first level only
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  EXPECT_EQ(r.outcome.code, Code::insufficient_data);
}

TEST(LatencyEstimator, CameraOnAnotherClockIsInconsistent) {
  ModelRig rig;
  // The camera stamps on a clock half a second behind the projector node's: each change appears
  // in frames stamped before its publish.
  const LatencySettings s = settings_for(0.016, 40);
  ModelRun run = run_model(rig, s);
  for (auto& f : run.frames) f.stamp_s -= 0.5;  // half a second early: each change precedes its publish
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  // Measured: 11 of 15 seen flips inconsistent.
  EXPECT_EQ(r.outcome.code, Code::quality_gate) << r.outcome.to_string();
  EXPECT_NE(r.outcome.detail.find("max_inconsistent_fraction"), std::string::npos);
}

TEST(LatencyEstimator, NonFiniteInputIsInvalid) {
  ModelRig rig;
  const LatencySettings s = settings_for(0.016, 10);
  ModelRun run = run_model(rig, s);
  run.frames[3].grey = std::nan("");
  EXPECT_EQ(estimate_latency(run.frames, run.flips, s).outcome.code, Code::invalid_input);
  run = run_model(rig, s);
  std::swap(run.flips[1], run.flips[2]);
  EXPECT_EQ(estimate_latency(run.frames, run.flips, s).outcome.code, Code::invalid_input);
}

TEST(LatencyEstimator, ResultYamlCarriesTheKeys) {
  ModelRig rig;
  const LatencySettings s = settings_for(0.016, 40);
  const ModelRun run = run_model(rig, s);
  const LatencyResult r = estimate_latency(run.frames, run.flips, s);
  const std::string yaml = result_yaml(r, "2026-12-18T19:00:00Z");
  for (const char* key : {"publish_to_photon_s: ", "std_s: ", "flips_seen: 40", "sub_frame: true", "outcome: ok",
                          "date: \"2026-12-18T19:00:00Z\"", "refresh_period_s: "}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
}

}  // namespace
}  // namespace mpar::latency_calibration
