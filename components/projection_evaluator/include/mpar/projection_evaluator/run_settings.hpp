// SPDX-License-Identifier: Apache-2.0
#pragma once
// The evaluator node's run: which files it reads, what it writes, how often it reports, when it
// ends. Middleware-free, so that the schedule and its live changes are tested without a node.

#include <cstdint>
#include <string>

#include <mpar/params/param_table.hpp>

namespace mpar::projection_evaluator {

/// The node's own settings (the evaluator's are EvaluatorSettings).
struct RunSettings {
  std::string scene_file = "params/scene_planar_wall.yaml";  ///< relative: to the share directory
  std::string content_file = "params/content_planar.yaml";   ///< planned points: the content's corners
  std::string bim_file;            ///< when set, the BIM model's planned points (with their surface) instead
  std::int64_t frames = 0;         ///< the run ends after this many results of the first method (0 = never)
  std::string csv_file;            ///< the table as CSV at the end ("" = none)
  std::string output_dir;          ///< PNG snapshots of the camera and projector images ("" = none)
  std::int64_t png_every_n = 60;   ///< every n-th image of each is saved (0 = none)
  double status_period_s = 1.0;    ///< status line on stderr at most this often (0 = none)
  bool shutdown_when_done = true;  ///< ask the process to exit after the report of `frames`

  /// Throws std::invalid_argument listing every rule of run_parameters() broken, after `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of RunSettings.
const params::Table<RunSettings>& run_parameters();

/// When the node prints its status line, saves a snapshot and ends the run. Not thread-safe
/// (the node calls it under its mutex).
class RunSchedule {
 public:
  /// Throws std::invalid_argument when settings.validate() does.
  explicit RunSchedule(RunSettings settings);

  const RunSettings& settings() const { return settings_; }
  /// Applies the settings marked live() in run_parameters() from the next call on. Throws
  /// std::invalid_argument if `settings` is invalid or differs in a restart-only setting (and
  /// leaves the schedule unchanged).
  void update_live_settings(const RunSettings& settings);

  /// True when a status line is due at steady time `now_ns`: the first call, then at most once
  /// per status_period_s (never when it is 0). A true answer starts the next period.
  bool status_due(std::int64_t now_ns);
  /// True for the images to save: index 0, png_every_n, 2 png_every_n, ... (none when 0).
  bool snapshot_due(std::uint64_t image_index) const;
  /// True once the first method has `frames_evaluated` >= frames (never when frames is 0).
  bool done(std::uint64_t frames_evaluated) const;

 private:
  RunSettings settings_;
  bool status_printed_ = false;
  std::int64_t last_status_ns_ = 0;
};

}  // namespace mpar::projection_evaluator
