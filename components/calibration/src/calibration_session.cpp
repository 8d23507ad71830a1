// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/calibration_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "mpar/calibration/calibration_files.hpp"
#include "mpar/calibration/calibration_report.hpp"
#include "mpar/planar_pose/rig_extrinsics.hpp"
#include "mpar/planar_pose/tag_map.hpp"

namespace mpar::calibration {

namespace {

std::string resolve(const std::string& share_dir, const std::string& path) {
  if (path.empty() || path[0] == '/' || share_dir.empty()) return path;
  return share_dir + "/" + path;
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

// Mean absolute grey difference of two 4x-downsampled frames.
double mean_difference(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty() || a.size() != b.size()) return 1e9;
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d)[0];
}

cv::Mat small_of(const cv::Mat& mono8) {
  cv::Mat s;
  cv::resize(mono8, s, cv::Size(mono8.cols / 4, mono8.rows / 4), 0, 0, cv::INTER_AREA);
  return s;
}

// Largest motion of the points two detections share; infinity when they share fewer than half.
double largest_motion_px(const BoardDetection& a, const BoardDetection& b) {
  double worst = 0.0;
  std::size_t shared = 0;
  for (std::size_t i = 0; i < a.ids.size(); ++i) {
    const auto it = std::find(b.ids.begin(), b.ids.end(), a.ids[i]);
    if (it == b.ids.end()) continue;
    ++shared;
    worst = std::max(worst, (a.camera_px[i] - b.camera_px[static_cast<std::size_t>(it - b.ids.begin())]).norm());
  }
  if (shared == 0 || 2 * shared < std::max(a.ids.size(), b.ids.size())) return INFINITY;
  return worst;
}

}  // namespace

int SessionResult::exit_code() const {
  if (outcome.ok()) return 0;
  if (outcome.code == Code::quality_gate) return 3;
  if (outcome.code == Code::degraded) return 0;
  return 1;
}

CalibrationSession::CalibrationSession(CalibrationRunSettings settings, const std::string& share_dir)
    : settings_(std::move(settings)), share_dir_(share_dir) {
  settings_.validate("calibration");
  if (settings_.board == BoardKind::tag_map) {
    const auto map = planar_pose::load_tag_map(resolve(share_dir_, settings_.tag_map_file));
    board_ = board_from_tag_map(map);
    settings_.detector.family = map.family;
    detector_ = std::make_unique<apriltag::Detector>(settings_.detector);
  } else {
    board_ = checkerboard_board(settings_.checkerboard_inner_cols, settings_.checkerboard_inner_rows,
                                settings_.checkerboard_square_m);
  }
  images_ = gray_code_patterns(settings_.gray_code);
  sequencer_ = std::make_unique<PatternSequencer>(static_cast<int>(images_.size()), settings_.settle_frames);
  if (settings_.mode == RunMode::check) {
    const std::string dir = settings_.calibration_dir;
    current_camera_ = planar_pose::load_camera_info(dir + "/camera.yaml");
    current_projector_ = planar_pose::load_camera_info(dir + "/projector.yaml");
    current_T_camera_projector_ =
        planar_pose::load_rig_extrinsics(dir + "/camera_projector_extrinsics.yaml").T_parent_child;
    if (current_projector_->width_px != settings_.gray_code.width_px ||
        current_projector_->height_px != settings_.gray_code.height_px)
      throw std::invalid_argument(
          dir + "/projector.yaml: the projector is " + std::to_string(current_projector_->width_px) + "x" +
          std::to_string(current_projector_->height_px) + " but the patterns are " +
          std::to_string(settings_.gray_code.width_px) + "x" + std::to_string(settings_.gray_code.height_px) +
          ": set gray_code.width_px / height_px to the projector's resolution");
  }
}

CalibrationSession::~CalibrationSession() = default;

void CalibrationSession::set_camera_guess(const planar_pose::CameraInfo& camera) {
  camera_guess_ = camera;
  if (coverage_) coverage_->set_camera_model(camera.K);
}

void CalibrationSession::set_projector_size(int width_px, int height_px) {
  projector_size_known_ = true;
  if (finished_ || (width_px == settings_.gray_code.width_px && height_px == settings_.gray_code.height_px)) return;
  result_.outcome = Outcome::failure(
      Code::invalid_input, "the projector reports " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                               " px but the patterns are " + std::to_string(settings_.gray_code.width_px) + "x" +
                               std::to_string(settings_.gray_code.height_px) +
                               ": set gray_code.width_px / gray_code.height_px to the projector's resolution");
  finished_ = true;
}

void CalibrationSession::request_capture() { capture_requested_ = true; }
void CalibrationSession::request_finish() { finish_requested_ = true; }

void CalibrationSession::say(FrameStep& step, SessionMessage::Level level, const std::string& key,
                             const std::string& text, std::int64_t stamp_ns) {
  if (!key.empty()) {
    for (auto& [k, last] : said_) {
      if (k != key) continue;
      if (static_cast<double>(stamp_ns - last) * 1e-9 < settings_.message_interval_s) return;
      last = stamp_ns;
      step.messages.push_back({level, text});
      return;
    }
    said_.emplace_back(key, stamp_ns);
  }
  step.messages.push_back({level, text});
}

BoardDetection CalibrationSession::detect_board(const cv::Mat& mono8) {
  if (settings_.board == BoardKind::checkerboard)
    return detect_checkerboard(mono8, settings_.checkerboard_inner_cols, settings_.checkerboard_inner_rows);
  const auto found = detector_->detect(mono8, "mono8");
  if (!found.outcome.ok()) {
    BoardDetection d;
    d.outcome = found.outcome;
    d.image_size = mono8.size();
    return d;
  }
  return board_points_from_tags(board_, found.detections, mono8.size());
}

const Eigen::Isometry3d* CalibrationSession::board_pose_guess(const BoardDetection& detection,
                                                              Eigen::Isometry3d& storage) const {
  if (!camera_guess_ || detection.ids.size() < 4) return nullptr;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (std::size_t i = 0; i < detection.ids.size(); ++i) {
    const int k = board_.index_of(detection.ids[i]);
    if (k < 0) continue;
    const auto& p = board_.points_board_m[static_cast<std::size_t>(k)];
    object.emplace_back(p.x(), p.y(), p.z());
    image.emplace_back(detection.camera_px[i].x(), detection.camera_px[i].y());
  }
  if (object.size() < 4) return nullptr;
  cv::Mat K(3, 3, CV_64F), D(1, 5, CV_64F, cv::Scalar(0)), rvec, tvec;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = camera_guess_->K(r, c);
  for (std::size_t i = 0; i < 5 && i < camera_guess_->D.size(); ++i)
    D.at<double>(0, static_cast<int>(i)) = camera_guess_->D[i];
  if (!cv::solvePnP(object, image, K, D, rvec, tvec, false, cv::SOLVEPNP_IPPE)) return nullptr;
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  storage.setIdentity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) storage.linear()(r, c) = R.at<double>(r, c);
    storage.translation()(r) = tvec.at<double>(r);
  }
  return &storage;
}

void CalibrationSession::start_sequence() {
  state_ = State::sequence;
  sequencer_->restart();
  frames_.clear();
  capture_requested_ = false;
}

FrameStep CalibrationSession::on_frame(std::int64_t stamp_ns, const cv::Mat& image, const std::string& encoding) {
  FrameStep step;
  if (finished_) {
    step.finished = true;
    return step;
  }
  cv::Mat mono8;
  if (image.empty() || image.depth() != CV_8U) {
    say(step, SessionMessage::Level::error, "bad_frame",
        "camera frame skipped: empty or not 8-bit (mono8, bgr8 or rgb8 are read)", stamp_ns);
    return step;
  }
  if (encoding == "mono8" && image.channels() == 1) {
    mono8 = image;
  } else if ((encoding == "bgr8" || encoding == "rgb8") && image.channels() == 3) {
    cv::cvtColor(image, mono8, encoding == "bgr8" ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
  } else {
    say(step, SessionMessage::Level::error, "bad_frame",
        "camera frame skipped: encoding '" + encoding + "' with " + std::to_string(image.channels()) +
            " channels (mono8, bgr8 or rgb8 are read)",
        stamp_ns);
    return step;
  }
  if (camera_width_px_ == 0) {
    camera_width_px_ = mono8.cols;
    camera_height_px_ = mono8.rows;
    coverage_ = std::make_unique<Coverage>(settings_.coverage, camera_width_px_, camera_height_px_,
                                           settings_.gray_code.width_px, settings_.gray_code.height_px);
    if (camera_guess_) coverage_->set_camera_model(camera_guess_->K);
  } else if (mono8.cols != camera_width_px_ || mono8.rows != camera_height_px_) {
    say(step, SessionMessage::Level::error, "frame_size",
        "camera frame skipped: " + std::to_string(mono8.cols) + "x" + std::to_string(mono8.rows) +
            " px, the run started with " + std::to_string(camera_width_px_) + "x" + std::to_string(camera_height_px_),
        stamp_ns);
    return step;
  }
  if (first_stamp_ns_ < 0) first_stamp_ns_ = stamp_ns;
  last_stamp_ns_ = stamp_ns;
  const bool out_of_time = settings_.max_duration_s > 0.0 &&
                           static_cast<double>(stamp_ns - first_stamp_ns_) * 1e-9 > settings_.max_duration_s;

  if (state_ == State::sequence) {
    if (sequencer_->offer(stamp_ns)) frames_.push_back(mono8.clone());
    if (sequencer_->done()) {
      // One more white frame tells whether the rig stayed where the sequence started.
      state_ = State::verify;
      sequencer_ = std::make_unique<PatternSequencer>(1, settings_.settle_frames);
    } else {
      step.show_image = sequencer_->current();
      sequencer_->note_shown(stamp_ns);
      return step;
    }
  }
  if (state_ == State::verify) {
    if (sequencer_->offer(stamp_ns)) {
      sequencer_ = std::make_unique<PatternSequencer>(static_cast<int>(images_.size()), settings_.settle_frames);
      state_ = State::wait_still;
      finish_view(mono8, step);
      if (finished_) {
        step.finished = true;
        return step;
      }
    } else {
      step.show_image = 0;
      sequencer_->note_shown(stamp_ns);
      return step;
    }
  }

  // wait_still: the white preview is on; look for a still board that adds coverage.
  step.show_image = 0;
  const int wanted = settings_.mode == RunMode::check ? settings_.check_views : settings_.max_views;
  const bool enough = settings_.mode == RunMode::calibrate && coverage_->enough();
  if (finish_requested_ || out_of_time || views() >= wanted || enough) {
    if (out_of_time)
      say(step, SessionMessage::Level::warn, "",
          "max_duration_s (" + fmt("%.0f", settings_.max_duration_s) + " s) reached with " + std::to_string(views()) +
              " views",
          stamp_ns);
    try {
      finish(step);
    } catch (const std::exception& e) {  // a solve that throws must end the run, not repeat every frame
      result_.outcome = Outcome::failure(
          Code::internal_error, std::string("the run's end failed: ") + e.what() + "; no calibration file was written");
      finished_ = true;
      say(step, SessionMessage::Level::error, "", "calibration run ended: " + result_.outcome.to_string(), stamp_ns);
    }
    step.finished = true;
    return step;
  }
  const cv::Mat small = small_of(mono8);
  if (!last_view_small_.empty() && mean_difference(small, last_view_small_) < settings_.moved_threshold_grey &&
      !capture_requested_) {
    say(step, SessionMessage::Level::info, "wait_move",
        waiting_reason_ + "; move the rig (or the board) to the next pose. " + coverage_->guidance(), stamp_ns);
    return step;
  }
  BoardDetection detection = detect_board(mono8);
  if (!detection.outcome.ok() || static_cast<int>(detection.ids.size()) < settings_.view.min_board_points) {
    still_count_ = 0;
    previous_ = BoardDetection{};
    say(step, SessionMessage::Level::warn, "no_board",
        detection.outcome.ok() ? "board partly in view: " + std::to_string(detection.ids.size()) + " points, " +
                                     std::to_string(settings_.view.min_board_points) +
                                     " needed (view.min_board_points): bring more of " + board_.name + " into view"
                               : detection.outcome.detail + ": point the rig at " + board_.name,
        stamp_ns);
    return step;
  }
  const double motion = previous_.ids.empty() ? INFINITY : largest_motion_px(detection, previous_);
  still_count_ = motion < settings_.still_threshold_px ? still_count_ + 1 : 0;
  previous_ = detection;
  if (still_count_ < settings_.still_frames) return step;
  if (settings_.capture == CaptureTrigger::on_request && !capture_requested_) {
    say(step, SessionMessage::Level::info, "wait_key",
        "board in view and still: press Enter to capture view " + std::to_string(views() + 1) + ". " +
            coverage_->guidance(),
        stamp_ns);
    return step;
  }
  if (settings_.mode == RunMode::calibrate && settings_.capture == CaptureTrigger::automatic) {
    CalibrationView candidate;
    for (std::size_t i = 0; i < detection.ids.size(); ++i) {
      BoardObservation o;
      o.id = detection.ids[i];
      const int k = board_.index_of(o.id);
      if (k >= 0) o.board_m = board_.points_board_m[static_cast<std::size_t>(k)];
      o.camera_px = detection.camera_px[i];
      candidate.points.push_back(o);
    }
    Eigen::Isometry3d T;
    const auto novelty = coverage_->novelty(candidate, board_pose_guess(detection, T));
    if (!novelty.adds_coverage) {
      last_view_small_ = small;
      waiting_reason_ = "this pose adds no coverage";
      say(step, SessionMessage::Level::info, "no_novelty",
          "this pose adds no coverage (" + novelty.why + "): " + coverage_->guidance(), stamp_ns);
      return step;
    }
  }
  if (!projector_size_known_ && views() == 0)
    say(step, SessionMessage::Level::warn, "projector_size",
        "no projector size received (projector/camera_info): the patterns are made for " +
            std::to_string(settings_.gray_code.width_px) + "x" + std::to_string(settings_.gray_code.height_px) +
            " px; if the projector runs at another resolution, set gray_code.width_px / height_px to it",
        stamp_ns);
  reference_ = detection;
  start_sequence();
  step.show_image = sequencer_->current();
  sequencer_->note_shown(stamp_ns);
  say(step, SessionMessage::Level::info, "",
      "capturing view " + std::to_string(views() + 1) + ": " + std::to_string(detection.ids.size()) +
          " board points in view, showing " + std::to_string(images_.size()) + " patterns",
      stamp_ns);
  return step;
}

void CalibrationSession::finish_view(const cv::Mat& white_now, FrameStep& step) {
  const std::int64_t stamp = last_stamp_ns_;
  capture_requested_ = false;  // a key pressed during the patterns must not capture this pose again
  const BoardDetection after = detect_board(white_now);
  const double motion = after.outcome.ok() ? largest_motion_px(after, reference_) : INFINITY;
  if (!(motion < 2.0 * settings_.still_threshold_px)) {
    say(step, SessionMessage::Level::warn, "",
        "view discarded: the rig or the board moved during the patterns (board points moved " + fmt("%.2f", motion) +
            " px, still_threshold_px x 2 allowed); hold still until the patterns end",
        stamp);
    still_count_ = 0;
    return;
  }
  const GrayCodeDecode decode = decode_gray_code(settings_.gray_code, frames_);
  frames_.clear();
  if (!decode.outcome.ok()) {
    say(step, SessionMessage::Level::warn, "",
        "view discarded: the patterns did not decode (" + decode.outcome.detail +
            "): is the projector on, pointed at the board, not over-exposed?",
        stamp);
    last_view_small_ = small_of(white_now);
    waiting_reason_ = "the patterns did not decode at this pose";
    return;
  }
  // The board as seen in the white frame of the sequence (the first capture).
  const ViewCapture capture = make_calibration_view(board_, reference_, decode, settings_.view);
  if (!capture.outcome.ok()) {
    say(step, SessionMessage::Level::warn, "", "view discarded: " + capture.outcome.detail, stamp);
    last_view_small_ = small_of(white_now);
    waiting_reason_ = "the view at this pose was discarded (" + capture.outcome.detail + ")";
    return;
  }
  Eigen::Isometry3d T;
  coverage_->add(capture.view, board_pose_guess(reference_, T));
  views_.push_back(capture.view);
  view_names_.push_back("view " + std::to_string(views_.size()) + " (stamp " + std::to_string(stamp) + " ns)");
  last_view_small_ = small_of(white_now);
  waiting_reason_ = "view " + std::to_string(views()) + " taken";
  char line[256];
  std::snprintf(line, sizeof line,
                "view %d: %d board points, %d with projector pixels (%d decoded camera pixels); coverage camera "
                "%.0f %%, projector %.0f %%",
                views(), capture.board_points, capture.projector_points, decode.decoded_pixels,
                100.0 * coverage_->camera_coverage(), 100.0 * coverage_->projector_coverage());
  say(step, SessionMessage::Level::info, "",
      std::string(line) + (settings_.mode == RunMode::calibrate ? ". " + coverage_->guidance() : ""), stamp);
}

void CalibrationSession::finish(FrameStep& step) {
  result_.views = views();
  if (settings_.mode == RunMode::check) {
    check_files(step);
  } else {
    solve_and_write(step);
  }
  finished_ = true;
  const auto level = result_.outcome.usable() ? SessionMessage::Level::info : SessionMessage::Level::error;
  say(step, level, "", "calibration run ended: " + result_.outcome.to_string(), last_stamp_ns_);
}

void CalibrationSession::check_files(FrameStep& step) {
  if (views_.empty()) {
    result_.outcome = Outcome::failure(
        Code::insufficient_data, "no view captured: the board was never in view and still with decodable patterns");
    return;
  }
  const auto check =
      check_calibration(device_intrinsics_of(*current_camera_), device_intrinsics_of(*current_projector_),
                        current_T_camera_projector_, views_, settings_.check);
  result_.check = check;
  if (!check.outcome.ok()) {
    result_.outcome = check.outcome;
  } else if (check.recalibrate) {
    result_.outcome = Outcome::failure(Code::quality_gate, check.advice);
  } else {
    result_.outcome = Outcome{Code::ok, check.advice};
  }
  // The check's own small report (the calibration report describes a solve).
  std::string text = "# mpar_calibrate --check of " + settings_.calibration_dir + "\n";
  text += "outcome: {code: " + std::string(code_name(result_.outcome.code)) + ", detail: \"" + result_.outcome.detail +
          "\"}\n";
  text += "recalibrate: " + std::string(check.recalibrate ? "true" : "false") + "\n";
  text += "camera_rms_px: " + fmt("%.4f", check.camera_rms_px) +
          "\nprojector_rms_px: " + fmt("%.4f", check.projector_rms_px) + "\n";
  text += "limits: {camera_rms_px: " + fmt("%.4f", settings_.check.recalibrate_camera_rms_px) +
          ", projector_rms_px: " + fmt("%.4f", settings_.check.recalibrate_projector_rms_px) + "}\nviews:\n";
  for (std::size_t i = 0; i < check.views.size(); ++i) {
    const auto& v = check.views[i];
    text += "  - {name: \"" + (i < view_names_.size() ? view_names_[i] : "view") +
            "\", code: " + code_name(v.outcome.code) + ", points: " + std::to_string(v.points) +
            ", projector_points: " + std::to_string(v.projector_points) +
            ", camera_rms_px: " + fmt("%.4f", v.camera_rms_px) +
            ", projector_rms_px: " + fmt("%.4f", v.projector_rms_px) + "}\n";
  }
  const std::string report_dir = settings_.calibration_dir + "/report";
  std::error_code ec;
  std::filesystem::create_directories(report_dir, ec);
  const Outcome w = write_file_atomically(report_dir + "/check.yaml", text);
  if (!w.ok()) say(step, SessionMessage::Level::error, "", "check report not written: " + w.detail, last_stamp_ns_);
}

void CalibrationSession::solve_and_write(FrameStep& step) {
  RigSolverInput input;
  input.views = views_;
  input.camera_width_px = camera_width_px_;
  input.camera_height_px = camera_height_px_;
  input.projector_width_px = settings_.gray_code.width_px;
  input.projector_height_px = settings_.gray_code.height_px;
  const RigCalibration cal = solve_rig_calibration(input, settings_.solver);
  result_.calibration = cal;
  const std::string dir = settings_.calibration_dir;
  CalibrationReportInput report;
  report.calibration = &cal;
  report.coverage = coverage_.get();
  report.view_names = view_names_;
  report.board_name = board_.name;
  if (!cal.outcome.ok()) {
    std::string what = cal.outcome.detail;
    if (cal.outcome.code == Code::insufficient_data)
      what += "; capture more views (coverage: " + coverage_->guidance() + ")";
    if (cal.outcome.code == Code::degenerate) what += "; add views tilted about both axes and at other distances";
    result_.outcome = Outcome::failure(cal.outcome.code, what + "; no calibration file was written");
    report.header = "This run's calibration was NOT written: " + result_.outcome.to_string();
    write_calibration_report(dir + "/report", report);
    return;
  }
  // A worse run must not replace a better calibration: measure the files already there on
  // this run's views.
  if (settings_.keep_better_existing) {
    try {
      const auto cam = planar_pose::load_camera_info(dir + "/camera.yaml");
      const auto proj = planar_pose::load_camera_info(dir + "/projector.yaml");
      const auto ext = planar_pose::load_rig_extrinsics(dir + "/camera_projector_extrinsics.yaml");
      if (proj.width_px == cal.projector.width_px && proj.height_px == cal.projector.height_px &&
          cam.width_px == cal.camera.width_px && cam.height_px == cal.camera.height_px) {
        // Both through the same check, and the new calibration on views it was not fitted to
        // (two-fold: each half measured by the calibration solved on the other half): its own
        // residuals would always favour it. With too few views for two solves, in-sample.
        const auto existing = check_calibration(device_intrinsics_of(cam), device_intrinsics_of(proj),
                                                ext.T_parent_child, views_, settings_.check);
        CalibrationCheck fresh =
            check_calibration(cal.camera, cal.projector, cal.T_camera_projector, views_, settings_.check);
        if (views() >= 2 * settings_.solver.min_views) {
          double cam_sq = 0.0, proj_sq = 0.0;
          bool folds_ok = true;
          for (int fold = 0; fold < 2 && folds_ok; ++fold) {
            RigSolverInput train = input;
            train.views.clear();
            std::vector<CalibrationView> test;
            for (int i = 0; i < views(); ++i)
              (i % 2 == fold ? test : train.views).push_back(views_[static_cast<std::size_t>(i)]);
            const RigCalibration half = solve_rig_calibration(train, settings_.solver);
            const CalibrationCheck c =
                check_calibration(half.camera, half.projector, half.T_camera_projector, test, settings_.check);
            folds_ok = half.outcome.ok() && c.outcome.ok();
            cam_sq += c.camera_rms_px * c.camera_rms_px;
            proj_sq += c.projector_rms_px * c.projector_rms_px;
          }
          if (folds_ok) {
            fresh.camera_rms_px = std::sqrt(cam_sq / 2.0);
            fresh.projector_rms_px = std::sqrt(proj_sq / 2.0);
          }
        }
        result_.check = existing;
        if (existing.outcome.ok() && fresh.outcome.ok() && existing.projector_rms_px <= fresh.projector_rms_px &&
            existing.camera_rms_px <= fresh.camera_rms_px) {
          result_.outcome = Outcome{Code::degraded,
                                    "the files in " + dir + " reproduce these views at least as well (camera " +
                                        fmt("%.3f", existing.camera_rms_px) + " px, projector " +
                                        fmt("%.3f", existing.projector_rms_px) + " px vs the new one's held-out " +
                                        fmt("%.3f", fresh.camera_rms_px) + " / " + fmt("%.3f", fresh.projector_rms_px) +
                                        " px): kept; set keep_better_existing false to replace them"};
          report.header =
              "This run's calibration was NOT written (the files there were kept): " + result_.outcome.detail;
          report.check = &existing;
          write_calibration_report(dir + "/report", report);
          return;
        }
      }
    } catch (const std::exception&) {
      // No usable files there yet: nothing to keep.
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // a failure shows in the write's outcome below
  char header[160];
  std::snprintf(header, sizeof header, "mpar_calibrate: %d views, camera RMS %.3f px, projector RMS %.3f px", views(),
                cal.camera_rms_px, cal.projector_rms_px);
  const std::string camera_file = dir + "/camera.yaml";
  const std::string projector_file = dir + "/projector.yaml";
  const std::string extrinsics_file = dir + "/camera_projector_extrinsics.yaml";
  // Three atomic writes are not one: when a later one fails, the earlier ones are put back from
  // their backups, so the folder never holds a mix of old and new files.
  std::vector<std::string> written;
  Outcome w = write_camera_info_yaml(camera_file, camera_info_of(cal.camera, "camera"), header);
  if (w.ok()) written.push_back(camera_file);
  if (w.ok()) w = write_camera_info_yaml(projector_file, camera_info_of(cal.projector, "projector"), header);
  if (w.ok()) written.push_back(projector_file);
  if (w.ok()) w = write_rig_extrinsics_yaml(extrinsics_file, cal.T_camera_projector, header);
  if (!w.ok()) {
    for (const auto& f : written) {
      std::error_code e;
      if (std::filesystem::exists(f + ".bak")) {
        std::filesystem::rename(f + ".bak", f, e);
      } else {
        std::filesystem::remove(f, e);
      }
    }
    result_.outcome = Outcome::failure(w.code, w.detail + "; the files written before it were restored");
    return;
  }
  result_.written_files = {camera_file, projector_file, extrinsics_file};
  const Outcome r = write_calibration_report(dir + "/report", report);
  if (!r.ok()) say(step, SessionMessage::Level::error, "", "report not written: " + r.detail, last_stamp_ns_);
  result_.outcome = Outcome{Code::ok, std::string(header) + "; written to " + dir};
}

}  // namespace mpar::calibration
