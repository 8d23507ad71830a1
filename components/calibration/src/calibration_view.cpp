// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/calibration_view.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace mpar::calibration {

namespace {

std::string size_text(cv::Size s) { return std::to_string(s.width) + " x " + std::to_string(s.height); }

}  // namespace

const params::Table<ViewSettings>& view_parameters() {
  using S = ViewSettings;
  static const params::Table<S> table = [] {
    params::Table<S> t = params::nested("local_homography", &S::local_homography, local_homography_parameters());
    t.push_back(params::field("min_board_points", &S::min_board_points, "",
                              "board points the camera must show, and that must get a projector pixel, for a view")
                    .range(4, 1000000));
    return t;
  }();
  return table;
}

void ViewSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(view_parameters(), *this);
  // The local homography's cross-field rules (its window must be odd) live in its validate();
  // once its table rules hold, what it still refuses is only those.
  if (errors.empty()) {
    try {
      local_homography.validate("local_homography");
    } catch (const std::invalid_argument& e) {
      errors.push_back(e.what());
    }
  }
  params::throw_if_any(source.empty() ? "calibration view settings" : source, errors);
}

ViewCapture make_calibration_view(const BoardModel& board, const BoardDetection& detection,
                                  const GrayCodeDecode& decode, const ViewSettings& settings) {
  settings.validate();
  ViewCapture out;
  if (detection.outcome.code == Code::invalid_input) {
    out.outcome = detection.outcome;
    return out;
  }
  if (!detection.outcome.ok()) {
    out.outcome = Outcome::failure(Code::insufficient_data, detection.outcome.detail.rfind("board not in view", 0) == 0
                                                                ? detection.outcome.detail
                                                                : "board not in view: " + detection.outcome.detail);
    return out;
  }
  if (detection.ids.size() != detection.camera_px.size()) {
    out.outcome = Outcome::failure(Code::invalid_input, "board detection of " + board.name + " has " +
                                                            std::to_string(detection.ids.size()) + " ids but " +
                                                            std::to_string(detection.camera_px.size()) + " points");
    return out;
  }
  // The decode must come from the same camera as the board image: a decode of another size (a
  // different camera, binning or ROI) would give each board point another pixel's projector code.
  if (decode.valid.size() != detection.image_size || decode.projector_x_px.size() != detection.image_size ||
      decode.projector_y_px.size() != detection.image_size) {
    out.outcome =
        Outcome::failure(Code::invalid_input, "the Gray code decode is " + size_text(decode.valid.size()) +
                                                  " px but the board image is " + size_text(detection.image_size) +
                                                  " px: both must come from the same camera at the same resolution");
    return out;
  }
  for (std::size_t i = 0; i < detection.ids.size(); ++i) {
    const int index = board.index_of(detection.ids[i]);
    if (index < 0) {
      out = ViewCapture{};
      out.outcome = Outcome::failure(Code::invalid_input, "board point id " + std::to_string(detection.ids[i]) +
                                                              " is not a point of " + board.name);
      return out;
    }
    BoardObservation o;
    o.id = detection.ids[i];
    o.board_m = board.points_board_m[static_cast<std::size_t>(index)];
    o.camera_px = detection.camera_px[i];
    const ProjectorPoint p =
        projector_point_at(decode, cv::Point2d(o.camera_px->x(), o.camera_px->y()), settings.local_homography);
    if (p.outcome.ok()) {
      o.projector_px = Eigen::Vector2d(p.projector_px.x, p.projector_px.y);
      ++out.projector_points;
    }
    out.point_outcomes.push_back(p.outcome);
    out.view.points.push_back(o);
  }
  out.board_points = static_cast<int>(out.view.points.size());
  if (out.board_points < settings.min_board_points) {
    out.outcome = Outcome::failure(Code::insufficient_data, "board not in view: " + std::to_string(out.board_points) +
                                                                " points of " + board.name + " detected, " +
                                                                std::to_string(settings.min_board_points) + " needed");
  } else if (out.projector_points < settings.min_board_points) {
    out.outcome = Outcome::failure(Code::insufficient_data,
                                   "patterns not decodable at the board: " + std::to_string(out.projector_points) +
                                       " of " + std::to_string(out.board_points) +
                                       " points decoded (projector off, occluded or over-exposed?), " +
                                       std::to_string(settings.min_board_points) + " needed");
  }
  return out;
}

Outcome check_projector_size(const GrayCodeSettings& gray, const planar_pose::CameraInfo& projector) {
  const cv::Size patterns(gray.width_px, gray.height_px);
  const cv::Size device(projector.width_px, projector.height_px);
  if (patterns.width <= 0 || patterns.height <= 0 || device.width <= 0 || device.height <= 0 || patterns != device) {
    return Outcome::failure(Code::invalid_input,
                            "the Gray code patterns are " + size_text(patterns) + " px but " +
                                (projector.camera_name.empty() ? std::string("the projector") : projector.camera_name) +
                                " is " + size_text(device) +
                                " px: the patterns must be made for the projector that shows them");
  }
  return Outcome::success();
}

}  // namespace mpar::calibration
