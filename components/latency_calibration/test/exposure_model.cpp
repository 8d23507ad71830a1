// SPDX-License-Identifier: Apache-2.0
#include "exposure_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace mpar::latency_calibration::test {

ModelRun run_model(const ModelRig& rig, const LatencySettings& settings) {
  ModelRun run;
  FlipSequencer sequencer(settings);
  const double refresh_s = 1.0 / rig.refresh_hz;
  struct Shown {
    double from_s;
    Level level;
  };
  std::vector<Shown> shown;  // what the projector shows from when; before the first: dark
  std::vector<double> stamps;
  int measured = 0;
  double latency_sum = 0.0;
  int latency_n = 0;
  for (int k = 0; k < rig.max_frames && !sequencer.finished(); ++k) {
    const double stamp = rig.camera_phase_s + k * rig.camera_period_s;
    stamps.push_back(stamp);
    const SequencerStep step = sequencer.on_frame();
    if (!step.flip) continue;
    const double published = stamp + 0.5 * rig.exposure_s + rig.transfer_s + rig.processing_s + step.publish_delay_s;
    // The first refresh boundary at or after the publish.
    const double boundary =
        rig.refresh_phase_s + std::ceil((published - rig.refresh_phase_s) / refresh_s - 1e-9) * refresh_s;
    const double onset = boundary + rig.lag_s;
    if (step.measured) ++measured;
    const bool stuck = rig.projector_stuck_after >= 0 && measured > rig.projector_stuck_after;
    run.flips.push_back(Flip{published + rig.stamp_offset_s, step.level});
    if (stuck) {
      run.onsets_s.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    shown.push_back({onset, step.level});
    run.onsets_s.push_back(onset);
    if (step.measured) {
      latency_sum += onset - published;
      ++latency_n;
    }
  }
  run.mean_latency_s = latency_n > 0 ? latency_sum / latency_n : 0.0;
  // Bright time of [a, b] from the piecewise-constant shown levels.
  const auto bright_time = [&shown](double a, double b) {
    double t = 0.0;
    for (std::size_t i = 0; i < shown.size(); ++i) {
      if (shown[i].level != Level::bright) continue;
      const double from = shown[i].from_s;
      const double until = i + 1 < shown.size() ? shown[i + 1].from_s : std::numeric_limits<double>::infinity();
      t += std::max(0.0, std::min(b, until) - std::max(a, from));
    }
    return t;
  };
  const auto bright_at = [&shown](double t) {
    Level level = Level::dark;
    for (const auto& s : shown) {
      if (s.from_s <= t) level = s.level;
    }
    return level == Level::bright;
  };
  std::mt19937_64 rng(rig.seed);
  std::normal_distribution<double> noise(0.0, rig.noise_grey);
  for (double stamp : stamps) {
    double fraction = 0.0;
    if (rig.exposure_s > 0.0) {
      fraction = bright_time(stamp - 0.5 * rig.exposure_s, stamp + 0.5 * rig.exposure_s) / rig.exposure_s;
    } else {
      fraction = bright_at(stamp) ? 1.0 : 0.0;
    }
    if (rig.camera_blind) fraction = 0.0;
    const double grey = rig.dark_grey + (rig.bright_grey - rig.dark_grey) * fraction + noise(rng);
    run.frames.push_back(CameraSample{stamp + rig.stamp_offset_s, settings.camera_exposure_s, grey});
  }
  return run;
}

}  // namespace mpar::latency_calibration::test
