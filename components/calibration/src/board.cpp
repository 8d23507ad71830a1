// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/board.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace mpar::calibration {

int BoardModel::index_of(int id) const {
  const auto it = std::find(ids.begin(), ids.end(), id);
  return it == ids.end() ? -1 : static_cast<int>(it - ids.begin());
}

BoardModel board_from_tag_map(const planar_pose::TagMap& map) {
  BoardModel board;
  board.name = map.name;
  board.family = map.family;
  for (std::size_t i = 0; i < map.tags.size() && i < map.corners_board_m.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      board.ids.push_back(tag_corner_id(map.tags[i].id, k));
      const Eigen::Vector2d& c = map.corners_board_m[i][static_cast<std::size_t>(k)];
      board.points_board_m.emplace_back(c.x(), c.y(), 0.0);
    }
  }
  return board;
}

BoardModel checkerboard_board(int inner_cols, int inner_rows, double square_m) {
  if (inner_cols < 2 || inner_rows < 2 || !std::isfinite(square_m) || !(square_m > 0.0)) {
    throw std::invalid_argument("checkerboard_board: " + std::to_string(inner_cols) + " x " +
                                std::to_string(inner_rows) + " inner corners, square " + std::to_string(square_m) +
                                " m: needs at least 2 x 2 corners and a finite square > 0");
  }
  BoardModel board;
  board.name = "checkerboard_" + std::to_string(inner_cols) + "x" + std::to_string(inner_rows);
  for (int row = 0; row < inner_rows; ++row) {
    for (int col = 0; col < inner_cols; ++col) {
      board.ids.push_back(row * inner_cols + col);
      board.points_board_m.emplace_back(col * square_m, -row * square_m, 0.0);
    }
  }
  return board;
}

BoardDetection board_points_from_tags(const BoardModel& board, const std::vector<apriltag::Detection>& detections,
                                      cv::Size image_size) {
  BoardDetection out;
  out.image_size = image_size;
  if (image_size.width <= 0 || image_size.height <= 0) {
    out.outcome = Outcome::failure(Code::invalid_input, "board points of " + board.name + ": image size " +
                                                            std::to_string(image_size.width) + " x " +
                                                            std::to_string(image_size.height) + " is not positive");
    return out;
  }
  // A tag id seen twice in one frame (a second print, a reflection) cannot be assigned: drop both.
  auto of_family = [&](const apriltag::Detection& d) {
    return board.family.empty() || d.family.empty() || d.family == board.family;
  };
  std::map<int, int> seen;
  for (const auto& d : detections) {
    if (of_family(d)) ++seen[d.id];
  }
  for (const auto& d : detections) {
    if (!of_family(d) || seen[d.id] != 1 || board.index_of(tag_corner_id(d.id, 0)) < 0) continue;
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d& c = d.corners_px[static_cast<std::size_t>(k)];
      if (!std::isfinite(c.x) || !std::isfinite(c.y)) {
        out.ids.clear();
        out.camera_px.clear();
        out.outcome = Outcome::failure(Code::invalid_input, "board points of " + board.name + ": tag " +
                                                                std::to_string(d.id) + " has a non-finite corner");
        return out;
      }
      const int id = tag_corner_id(d.id, k);
      if (board.index_of(id) < 0) continue;  // a board built from part of a map
      out.ids.push_back(id);
      out.camera_px.emplace_back(c.x, c.y);
    }
  }
  if (out.ids.empty()) {
    out.outcome = Outcome::failure(Code::insufficient_data, "board not in view: no tag of " + board.name + " detected");
  }
  return out;
}

BoardDetection detect_checkerboard(const cv::Mat& mono8, int inner_cols, int inner_rows) {
  BoardDetection out;
  const std::string name = "checkerboard " + std::to_string(inner_cols) + " x " + std::to_string(inner_rows);
  if (mono8.empty() || mono8.type() != CV_8UC1) {
    out.outcome = Outcome::failure(Code::invalid_input, name + ": image must be a non-empty mono8 (CV_8UC1), got " +
                                                            (mono8.empty() ? std::string("an empty image")
                                                                           : "type " + std::to_string(mono8.type())));
    return out;
  }
  out.image_size = mono8.size();
  if (inner_cols < 2 || inner_rows < 2) {
    out.outcome = Outcome::failure(Code::invalid_input, name + ": needs at least 2 x 2 inner corners");
    return out;
  }
  std::vector<cv::Point2f> corners;
  // FAST_CHECK: a frame without the board is refused in milliseconds instead of seconds.
  const bool found =
      cv::findChessboardCorners(mono8, cv::Size(inner_cols, inner_rows), corners,
                                cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
  if (!found || corners.size() != static_cast<std::size_t>(inner_cols * inner_rows)) {
    out.outcome = Outcome::failure(Code::insufficient_data, "board not in view: " + name + " not found");
    return out;
  }
  // The subpixel window must stay inside one square: half the smallest corner spacing, at most 5.
  double spacing_px = 1e9;
  for (int r = 0; r < inner_rows; ++r) {
    for (int c = 0; c + 1 < inner_cols; ++c) {
      const auto i = static_cast<std::size_t>(r * inner_cols + c);
      spacing_px = std::min(spacing_px, static_cast<double>(cv::norm(corners[i + 1] - corners[i])));
    }
  }
  const int half_window = std::clamp(static_cast<int>(spacing_px / 2.0) - 1, 1, 5);
  cv::cornerSubPix(mono8, corners, cv::Size(half_window, half_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  // findChessboardCorners may start at either end (the board's 180 deg symmetry): id 0 is the end
  // nearer the image's top-left.
  if (corners.front().x + corners.front().y > corners.back().x + corners.back().y) {
    std::reverse(corners.begin(), corners.end());
  }
  for (std::size_t i = 0; i < corners.size(); ++i) {
    out.ids.push_back(static_cast<int>(i));
    // findChessboardCorners and cornerSubPix use OpenCV's convention (integer = pixel centre).
    out.camera_px.emplace_back(corners[i].x, corners[i].y);
  }
  return out;
}

}  // namespace mpar::calibration
