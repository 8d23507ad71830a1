// SPDX-License-Identifier: Apache-2.0
#pragma once

// One calibration run (or one check of the current files), driven frame by frame: the camera
// frames come in, the session says which projector image answers each. It waits until the board
// is in view and the rig is still and the view adds coverage (or until a capture is requested),
// shows the Gray code sequence frame-exactly (PatternSequencer), checks that the rig did not move,
// decodes the view, and when the views suffice solves, writes the three calibration files
// atomically (keeping backups and never replacing better files) and the report. The node is a
// thin adapter: it converts messages and publishes what the session returns. Middleware-free.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "mpar/apriltag_detector/detector.hpp"
#include "mpar/calibration/board.hpp"
#include "mpar/calibration/calibration_check.hpp"
#include "mpar/calibration/calibration_view.hpp"
#include "mpar/calibration/coverage.hpp"
#include "mpar/calibration/gray_code.hpp"
#include "mpar/calibration/pattern_sequencer.hpp"
#include "mpar/calibration/rig_solver.hpp"
#include "mpar/outcome/outcome.hpp"
#include "mpar/params/param_table.hpp"
#include "mpar/planar_pose/camera_info.hpp"

namespace mpar::calibration {

/// What a run does.
enum class RunMode { calibrate, check };
/// The calibration target.
enum class BoardKind { tag_map, checkerboard };
/// When a view is captured.
enum class CaptureTrigger { automatic, on_request };

/// Every setting of a run: its own and those of the pieces it drives (nested tables).
struct CalibrationRunSettings {
  /// calibrate: capture views until they suffice, solve, write the files and the report; check:
  /// capture check_views views and measure how far the files in calibration_dir are off.
  RunMode mode = RunMode::calibrate;
  BoardKind board = BoardKind::tag_map;
  /// Tag poster map (board = tag_map): the same file the pose estimator reads. Relative: the share directory.
  std::string tag_map_file = "params/tag_map_wall.yaml";
  int checkerboard_inner_cols = 9;      ///< board = checkerboard: inner corners per row
  int checkerboard_inner_rows = 6;      ///< board = checkerboard: inner corners per column
  double checkerboard_square_m = 0.04;  ///< board = checkerboard: square edge
  /// Folder of camera.yaml, projector.yaml and camera_projector_extrinsics.yaml: written by
  /// calibrate (previous files kept as .bak), read by check. The report goes to <dir>/report.
  std::string calibration_dir = "mpar_calibration";
  /// automatic: capture when the board is in view, the rig is still and the view adds coverage;
  /// on_request: when request_capture() was called (a key press in mpar_calibrate) and the rig is still.
  CaptureTrigger capture = CaptureTrigger::automatic;
  /// Camera frames skipped after each projector image change (PatternSequencer): 0 on the
  /// simulated rig in lock-step, the projector's latency in frames (2-3) on hardware.
  int settle_frames = 0;
  /// Consecutive frames whose board points move less than still_threshold_px: the rig is still.
  int still_frames = 2;
  double still_threshold_px = 0.25;
  /// Mean absolute grey difference (image downsampled 4x) from the last view's white frame
  /// below which the rig is taken as not moved since that view (no new detection is tried).
  double moved_threshold_grey = 4.0;
  /// calibrate: solve once this many views were captured, even if coverage says more would help.
  int max_views = 16;
  /// check: views measured before the verdict.
  int check_views = 1;
  /// Keep the files already in calibration_dir when they reproduce this run's views at least as
  /// well as the new calibration does on views it was not fitted to (two-fold cross-validation;
  /// in-sample below 2 x solver.min_views views): a worse run never replaces a better calibration.
  bool keep_better_existing = true;
  /// Sim-time or hardware seconds (camera stamps) after which the run stops waiting for views:
  /// it solves with what it has (or fails naming what is missing). 0 = no limit.
  double max_duration_s = 0.0;
  /// Ask the process to exit when the run has ended (the node; mpar_calibrate exits anyway).
  bool shutdown_when_done = true;
  /// Seconds between two repeats of the same waiting message (rate limit, camera stamps).
  double message_interval_s = 2.0;

  GrayCodeSettings gray_code;
  ViewSettings view;
  RigSolverSettings solver;
  CoverageSettings coverage;
  CheckSettings check;
  apriltag::DetectorSettings detector;

  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of CalibrationRunSettings (with the nested tables under gray_code.,
/// view., solver., coverage., check., detector.).
const params::Table<CalibrationRunSettings>& calibration_run_parameters();

/// A line for the log.
struct SessionMessage {
  enum class Level { info, warn, error } level = Level::info;
  std::string text;
};

/// What to do after one camera frame.
struct FrameStep {
  /// Index into CalibrationSession::projector_images() to publish, stamped with the frame's
  /// stamp; -1: publish nothing.
  int show_image = -1;
  std::vector<SessionMessage> messages;
  bool finished = false;  ///< the run has ended: see CalibrationSession::result()
};

/// How a run ended.
struct SessionResult {
  /// ok: calibrated and written, or checked and within limits; quality_gate: check says
  /// recalibrate; degraded: solved, but the files in calibration_dir were kept as better; else
  /// what stopped it (insufficient_data: too few views / board never seen / patterns never decoded;
  /// degenerate: the views do not constrain the intrinsics; invalid_input: a frame or the
  /// projector size does not match; internal_error: a file could not be written).
  Outcome outcome;
  std::optional<RigCalibration> calibration;  ///< calibrate: the solve (also when not written)
  std::optional<CalibrationCheck> check;      ///< check: the verdict; calibrate: the existing files on this run's views
  std::vector<std::string> written_files;
  int views = 0;
  /// 0 ok, 1 failed, 3 check says recalibrate (the exit code of mpar_calibrate).
  int exit_code() const;
};

/// One run. Not thread-safe: the node calls it from one callback at a time.
class CalibrationSession {
 public:
  /// Loads the board (tag map or checkerboard) and, for check, the current files. `share_dir`
  /// resolves relative file names. Throws std::invalid_argument for invalid settings or files.
  CalibrationSession(CalibrationRunSettings settings, const std::string& share_dir = "");
  ~CalibrationSession();

  /// The images the node may be asked to publish (mono8, projector size): the Gray code
  /// sequence; image 0 is all-white and doubles as the preview shown while waiting.
  const std::vector<cv::Mat>& projector_images() const { return images_; }

  /// The camera's calibration as the camera_info topic gives it (before calibration): used only
  /// to tell how the board is tilted for the coverage guidance. Optional.
  void set_camera_guess(const planar_pose::CameraInfo& camera);
  /// The projector size the projector driver reports: a mismatch with gray_code.width_px /
  /// height_px ends the run (invalid_input), since the decoded codes would mean other pixels.
  void set_projector_size(int width_px, int height_px);

  /// One camera frame: mono8, bgr8 or rgb8. Bad frames give an error message and are skipped.
  FrameStep on_frame(std::int64_t stamp_ns, const cv::Mat& image, const std::string& encoding);

  /// A capture request (on_request), or the end of captures: solve (calibrate) or judge (check) now.
  void request_capture();
  void request_finish();

  bool finished() const { return finished_; }
  const SessionResult& result() const { return result_; }
  const CalibrationRunSettings& settings() const { return settings_; }
  int views() const { return static_cast<int>(views_.size()); }

 private:
  enum class State { wait_still, sequence, verify };
  void start_sequence();
  void finish_view(const cv::Mat& white_now, FrameStep& step);
  void finish(FrameStep& step);
  void solve_and_write(FrameStep& step);
  void check_files(FrameStep& step);
  void say(FrameStep& step, SessionMessage::Level level, const std::string& key, const std::string& text,
           std::int64_t stamp_ns);
  BoardDetection detect_board(const cv::Mat& mono8);
  const Eigen::Isometry3d* board_pose_guess(const BoardDetection& detection, Eigen::Isometry3d& storage) const;

  CalibrationRunSettings settings_;
  std::string share_dir_;
  BoardModel board_;
  std::vector<cv::Mat> images_;
  std::unique_ptr<apriltag::Detector> detector_;
  std::unique_ptr<Coverage> coverage_;
  std::optional<planar_pose::CameraInfo> camera_guess_;
  // check: the files measured
  std::optional<planar_pose::CameraInfo> current_camera_, current_projector_;
  Eigen::Isometry3d current_T_camera_projector_ = Eigen::Isometry3d::Identity();

  State state_ = State::wait_still;
  std::unique_ptr<PatternSequencer> sequencer_;
  std::vector<cv::Mat> frames_;  // captures of the current sequence
  BoardDetection reference_;     // the board when the sequence started
  BoardDetection previous_;      // the board in the previous frame (stillness)
  int still_count_ = 0;
  cv::Mat last_view_small_;     // the last view's white frame, downsampled
  std::string waiting_reason_;  // why the session waits for the rig to move
  bool projector_size_known_ = false;
  bool capture_requested_ = false;
  bool finish_requested_ = false;
  std::vector<CalibrationView> views_;
  std::vector<std::string> view_names_;
  std::int64_t first_stamp_ns_ = -1;
  std::int64_t last_stamp_ns_ = 0;
  int camera_width_px_ = 0, camera_height_px_ = 0;
  std::vector<std::pair<std::string, std::int64_t>> said_;  // message key -> last stamp
  bool finished_ = false;
  SessionResult result_;
};

}  // namespace mpar::calibration
