// SPDX-License-Identifier: Apache-2.0
// The parameter table of a calibration run: its own rows, then the tables of the pieces it drives.
#include <stdexcept>
#include <string>
#include <vector>

#include "mpar/calibration/calibration_session.hpp"

namespace mpar::calibration {

const params::Table<CalibrationRunSettings>& calibration_run_parameters() {
  using S = CalibrationRunSettings;
  static const params::Table<S> table = [] {
    params::Table<S> t{
        params::choice("mode", &S::mode, {{"calibrate", RunMode::calibrate}, {"check", RunMode::check}},
                       "calibrate: capture views, solve, write files and report; check: measure the current files"),
        params::choice("board", &S::board, {{"tag_map", BoardKind::tag_map}, {"checkerboard", BoardKind::checkerboard}},
                       "tag_map: the tag poster of tag_map_file; checkerboard: a printed checkerboard"),
        params::field("tag_map_file", &S::tag_map_file, "",
                      "tag poster map (the pose estimator's); relative: the share directory"),
        params::field("checkerboard_inner_cols", &S::checkerboard_inner_cols, "", "checkerboard: inner corners per row")
            .at_least(2),
        params::field("checkerboard_inner_rows", &S::checkerboard_inner_rows, "",
                      "checkerboard: inner corners per column")
            .at_least(2),
        params::field("checkerboard_square_m", &S::checkerboard_square_m, "m", "checkerboard: square edge").above(0.0),
        params::field(
            "calibration_dir", &S::calibration_dir, "",
            "folder of camera.yaml, projector.yaml, camera_projector_extrinsics.yaml (written / checked) and report/"),
        params::choice("capture", &S::capture,
                       {{"automatic", CaptureTrigger::automatic}, {"on_request", CaptureTrigger::on_request}},
                       "automatic: when the rig is still and the view adds coverage; on_request: on a key press"),
        params::field(
            "settle_frames", &S::settle_frames, "",
            "camera frames skipped after each pattern change (0 sim lock-step; projector latency on hardware)")
            .range(0, 30),
        params::field("still_frames", &S::still_frames, "", "consecutive still frames before a capture").range(1, 100),
        params::field("still_threshold_px", &S::still_threshold_px, "px",
                      "largest board point motion between frames that counts as still")
            .above(0.0),
        params::field("moved_threshold_grey", &S::moved_threshold_grey, "",
                      "mean grey difference from the last view below which the rig has not moved")
            .above(0.0),
        params::field("max_views", &S::max_views, "", "calibrate: solve after this many views").range(1, 200),
        params::field("check_views", &S::check_views, "", "check: views measured before the verdict").range(1, 50),
        params::field(
            "keep_better_existing", &S::keep_better_existing, "",
            "keep files in calibration_dir that reproduce this run's views at least as well (new one held out)"),
        params::field("max_duration_s", &S::max_duration_s, "s",
                      "stop waiting for views after this long (camera stamps); 0 = no limit")
            .at_least(0.0),
        params::field("shutdown_when_done", &S::shutdown_when_done, "",
                      "ask the process to exit when the run has ended"),
        params::field("message_interval_s", &S::message_interval_s, "s", "repeat interval of a waiting message")
            .above(0.0),
    };
    auto append = [&t](params::Table<S> rows) {
      for (auto& r : rows) t.push_back(std::move(r));
    };
    append(params::nested("gray_code", &S::gray_code, gray_code_parameters()));
    append(params::nested("view", &S::view, view_parameters()));
    append(params::nested("solver", &S::solver, rig_solver_parameters()));
    append(params::nested("coverage", &S::coverage, coverage_parameters()));
    append(params::nested("check", &S::check, check_parameters()));
    append(params::nested("detector", &S::detector, apriltag::detector_parameters()));
    return t;
  }();
  return table;
}

void CalibrationRunSettings::validate(const std::string& source) const {
  // This struct's own rows; the nested structs' validate() checks their rows and cross-field rules.
  std::vector<std::string> v;
  for (const auto& f : calibration_run_parameters()) {
    if (f.name.find('.') != std::string::npos) continue;
    for (auto& line : params::rule_violations(f, f.get(*this))) v.push_back(std::move(line));
  }
  auto nested_rules = [&v](const std::string& prefix, auto validate) {
    try {
      validate();
    } catch (const std::invalid_argument& e) {
      v.push_back(prefix + e.what());
    }
  };
  nested_rules("gray_code: ", [&] { gray_code.validate(); });
  nested_rules("view: ", [&] { view.validate(); });
  nested_rules("solver: ", [&] { solver.validate(); });
  nested_rules("coverage: ", [&] { coverage.validate(); });
  nested_rules("check: ", [&] { check.validate(); });
  nested_rules("detector: ", [&] { detector.validate(); });
  if (board == BoardKind::tag_map && tag_map_file.empty()) v.push_back("tag_map_file: must be set for board tag_map");
  if (calibration_dir.empty()) v.push_back("calibration_dir: must be set");
  // Coverage "enough" and max_views end the run: with fewer views than the solver needs it would fail.
  if (coverage.min_views < solver.min_views)
    v.push_back("coverage.min_views = " + std::to_string(coverage.min_views) + ": must be >= solver.min_views (" +
                std::to_string(solver.min_views) + ")");
  if (max_views < solver.min_views)
    v.push_back("max_views = " + std::to_string(max_views) + ": must be >= solver.min_views (" +
                std::to_string(solver.min_views) + ")");
  params::throw_if_any(source, v);
}

}  // namespace mpar::calibration
