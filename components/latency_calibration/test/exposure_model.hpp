// SPDX-License-Identifier: Apache-2.0
#pragma once

// An exposure model of a camera watching a projector, independent of the simulator: the camera
// runs on its own clock (period and phase), each frame integrates what the projector shows over its
// exposure, arrives after a transfer delay, and the node answers it after a processing delay plus
// the sequencer's dither; the projector latches a frame at the first refresh boundary at or after
// its publish and shows it from that boundary + the display lag until the next one replaces it.

#include <cstdint>
#include <vector>

#include "mpar/latency_calibration/latency_calibration.hpp"

namespace mpar::latency_calibration::test {

struct ModelRig {
  double camera_period_s = 1.0 / 29.97;  // not locked to the projector (as on hardware)
  double camera_phase_s = 0.0037;
  double exposure_s = 0.016;
  double transfer_s = 0.004;    // mid-exposure + exposure / 2 + this = arrival at the node
  double processing_s = 0.002;  // arrival -> publish, before the dither
  double refresh_hz = 60.0;
  double refresh_phase_s = 0.0011;
  double lag_s = 0.025;  // refresh boundary -> photons
  double dark_grey = 20.0;
  double bright_grey = 220.0;
  double noise_grey = 1.5;
  double stamp_offset_s = 0.0;     // camera stamps on another clock: stamp = true time + this
  bool camera_blind = false;       // the camera sees the ambient only
  int projector_stuck_after = -1;  // >= 0: flips after this many measured flips are not shown
  std::uint64_t seed = 7;
  int max_frames = 100000;
};

struct ModelRun {
  std::vector<CameraSample> frames;
  std::vector<Flip> flips;
  std::vector<double> onsets_s;  // true first photon of each flip (NaN when not shown)
  double mean_latency_s = 0.0;   // mean over the measured, shown flips of onset - publish
};

/// Runs the sequencer of `settings` against the model until it is finished.
ModelRun run_model(const ModelRig& rig, const LatencySettings& settings);

}  // namespace mpar::latency_calibration::test
