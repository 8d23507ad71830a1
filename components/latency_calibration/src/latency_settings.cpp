// SPDX-License-Identifier: Apache-2.0
#include <string>
#include <vector>

#include "mpar/latency_calibration/latency_calibration.hpp"

namespace mpar::latency_calibration {

const params::Table<LatencySettings>& latency_parameters() {
  using S = LatencySettings;
  static const params::Table<S> table = {
      params::field("flips", &S::flips, "",
                    "measured flips per run: more flips give more onsets inside exposures (about exposure / frame "
                    "period of them are timed sub-frame)")
          .range(1, 100000),
      params::field("lead_in_frames", &S::lead_in_frames, "", "frames of the dark level before the first flip")
          .range(1, 10000),
      params::field("hold_frames_min", &S::hold_frames_min, "",
                    "camera frames a level is held at least: must exceed the latency plus one frame")
          .range(2, 10000),
      params::field("hold_frames_max", &S::hold_frames_max, "", "camera frames a level is held at most")
          .range(2, 10000),
      params::field("publish_dither_s", &S::publish_dither_s, "s",
                    "a flip is published after a delay uniform in [0, this): spreads the publishes over the refresh "
                    "phase (use a whole number of refresh periods); 0 in lock-step, where the sim models the publish")
          .range(0.0, 1.0),
      params::field("seed", &S::seed, "", "seed of the hold and dither draws").at_least(0),
      params::field("dark_value", &S::dark_value, "", "projector grey of the dark level").range(0, 255),
      params::field("bright_value", &S::bright_value, "", "projector grey of the bright level").range(0, 255),
      params::field("projector_region_px", &S::projector_region_px, "px",
                    "projector region [x, y, w, h] that flips; all 0 = the whole frame")
          .at_least(0),
      params::field("camera_region_px", &S::camera_region_px, "px",
                    "camera region [x, y, w, h] whose mean grey is measured; all 0 = the whole frame")
          .at_least(0),
      params::field("camera_exposure_s", &S::camera_exposure_s, "s",
                    "the camera's exposure time; 0 = unknown: onsets bounded by frames (frame-period resolution)")
          .range(0.0, 1.0),
      params::field("max_latency_s", &S::max_latency_s, "s",
                    "a change not seen this long after its publish counts as not seen")
          .above(0.0),
      params::field("min_contrast_grey", &S::min_contrast_grey, "",
                    "settled bright - dark camera grey below this: the calibration sees nothing")
          .above(0.0),
      params::field("partial_margin", &S::partial_margin, "",
                    "a frame whose changed fraction is in [m, 1 - m] times the onset inside its exposure; larger "
                    "against noise, fewer sub-frame flips")
          .range(0.0, 0.45),
      params::field("min_flips_used", &S::min_flips_used, "", "fewer timed flips than this: no result")
          .range(1, 100000),
      params::field("max_latency_spread_s", &S::max_latency_spread_s, "s",
                    "max - min latency of the flips used above this: inconsistent onsets (a refresh period plus "
                    "the timing resolution is expected)")
          .above(0.0),
      params::field("onset_tolerance_s", &S::onset_tolerance_s, "s",
                    "a sub-frame onset agrees with the refresh lattice model within this (or 3 x the timing "
                    "resolution): timing noise, and half the exposure step of a simulator rendering sub-frames")
          .range(0.0, 0.1),
      params::field("max_inconsistent_fraction", &S::max_inconsistent_fraction, "",
                    "seen flips the camera saw change back before the next flip (or before their publish), above "
                    "this fraction: inconsistent onsets")
          .range(0.0, 1.0),
      params::field("output_file", &S::output_file, "",
                    "result YAML the node writes (atomic, previous kept as .bak); empty = not written"),
      params::field("shutdown_when_done", &S::shutdown_when_done, "",
                    "the node asks its process to exit once the result is written"),
  };
  return table;
}

void LatencySettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(latency_parameters(), *this);
  if (hold_frames_min > hold_frames_max) {
    errors.push_back("hold_frames_min = " + params::to_string(static_cast<std::int64_t>(hold_frames_min)) +
                     ": must be <= hold_frames_max = " + params::to_string(static_cast<std::int64_t>(hold_frames_max)));
  }
  if (dark_value >= bright_value) {
    errors.push_back("dark_value = " + params::to_string(static_cast<std::int64_t>(dark_value)) +
                     ": must be below bright_value = " + params::to_string(static_cast<std::int64_t>(bright_value)));
  }
  if (projector_region_px.size() != 4) errors.push_back("projector_region_px: must have four values [x, y, w, h]");
  if (camera_region_px.size() != 4) errors.push_back("camera_region_px: must have four values [x, y, w, h]");
  params::throw_if_any(source.empty() ? "latency calibration settings" : source, errors);
}

}  // namespace mpar::latency_calibration
