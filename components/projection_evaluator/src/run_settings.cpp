// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_evaluator/run_settings.hpp"

#include <stdexcept>
#include <utility>
#include <vector>

namespace mpar::projection_evaluator {

const params::Table<RunSettings>& run_parameters() {
  using S = RunSettings;
  static const params::Table<S> table = {
      params::field("scene_file", &S::scene_file, "",
                    "sim_rig scene the true projector casts onto (relative: share dir)"),
      params::field("content_file", &S::content_file, "", "planar content whose corners are the planned points"),
      params::field("bim_file", &S::bim_file, "",
                    "BIM model file whose planned points (with their surface) are measured instead (\"\" = content)"),
      params::field("frames", &S::frames, "",
                    "the run ends after this many results of the first tracking topic, lost ones included (0 = never)")
          .at_least(0),
      params::field("csv_file", &S::csv_file, "", "the table as CSV at the end of the run (\"\" = none)"),
      params::field("output_dir", &S::output_dir, "",
                    "folder of PNG snapshots of the camera and projector images (\"\" = none)"),
      params::field("png_every_n", &S::png_every_n, "", "every n-th camera and projector image is saved (0 = none)")
          .at_least(0)
          .live(),
      params::field("status_period_s", &S::status_period_s, "s", "status line on stderr at most this often (0 = none)")
          .range(0.0, 3600.0)
          .live(),
      params::field("shutdown_when_done", &S::shutdown_when_done, "",
                    "ask the process to exit after the report of `frames`"),
  };
  return table;
}

void RunSettings::validate(const std::string& source) const {
  params::throw_if_any(source.empty() ? "projection evaluator run settings" : source,
                       params::violations(run_parameters(), *this));
}

namespace {

const RunSettings& validated(const RunSettings& s) {
  s.validate();
  return s;
}

}  // namespace

RunSchedule::RunSchedule(RunSettings settings) : settings_(validated(settings)) {}

void RunSchedule::update_live_settings(const RunSettings& settings) {
  settings.validate("projection evaluator");
  std::string fixed;
  for (const auto& f : run_parameters()) {
    if (f.change != params::Change::live && f.get(settings) != f.get(settings_)) {
      fixed += (fixed.empty() ? "" : ", ") + f.name;
    }
  }
  if (!fixed.empty()) throw std::invalid_argument("projection evaluator: " + fixed + " can only be set at start");
  settings_ = settings;
}

bool RunSchedule::status_due(std::int64_t now_ns) {
  if (settings_.status_period_s <= 0.0) return false;
  if (status_printed_ && static_cast<double>(now_ns - last_status_ns_) * 1e-9 < settings_.status_period_s) return false;
  status_printed_ = true;
  last_status_ns_ = now_ns;
  return true;
}

bool RunSchedule::snapshot_due(std::uint64_t image_index) const {
  return settings_.png_every_n > 0 && image_index % static_cast<std::uint64_t>(settings_.png_every_n) == 0;
}

bool RunSchedule::done(std::uint64_t frames_evaluated) const {
  return settings_.frames > 0 && frames_evaluated >= static_cast<std::uint64_t>(settings_.frames);
}

}  // namespace mpar::projection_evaluator
