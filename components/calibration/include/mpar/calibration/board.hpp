// SPDX-License-Identifier: Apache-2.0
#pragma once

// Calibration targets: the board's points in its own frame (the tag poster's tag corners, or a
// checkerboard's inner corners) and where one camera frame shows them. Middleware-free.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <mpar/apriltag_detector/detector.hpp>
#include <mpar/outcome/outcome.hpp>
#include <mpar/planar_pose/tag_map.hpp>

namespace mpar::calibration {

/// A planar calibration target: each point's id and position in the board frame (z = 0).
struct BoardModel {
  std::string name;
  /// The tag family of a tag board (board_from_tag_map), empty otherwise: detections of another
  /// family are not the board's even where their ids match.
  std::string family;
  std::vector<int> ids;                         ///< unique
  std::vector<Eigen::Vector3d> points_board_m;  ///< same order as ids; z = 0

  /// Index into ids / points_board_m, or -1.
  int index_of(int id) const;
};

/// The tag poster as a calibration target: the 4 corners of every tag in the map's board frame
/// (TagMap::corners_board_m: the plane z = 0, z out of the tag faces), id = 4 * tag_id + corner
/// index in apriltag order (0 bottom-left, 1 bottom-right, 2 top-right, 3 top-left as printed).
BoardModel board_from_tag_map(const planar_pose::TagMap& map);

/// The id of a tag corner in board_from_tag_map.
inline int tag_corner_id(int tag_id, int corner) { return 4 * tag_id + corner; }

/// A checkerboard of inner_cols x inner_rows inner corners square_m apart. Points row-major from
/// the top-left inner corner as printed, id = row * inner_cols + col. Board frame as the tag
/// poster's: origin at the top-left inner corner, x right, y UP, z out of the printed face, so
/// point (row, col) is (col * square_m, -row * square_m, 0). Throws std::invalid_argument for
/// fewer than 2 columns or rows, or a square that is not finite and > 0.
BoardModel checkerboard_board(int inner_cols, int inner_rows, double square_m);

/// Where one camera frame shows a board's points.
struct BoardDetection {
  /// insufficient_data: no board point found (board not in view, the detail says which board);
  /// invalid_input: a wrong image (empty, not CV_8UC1). ok otherwise.
  Outcome outcome;
  std::vector<int> ids;                    ///< board point ids, each once
  std::vector<Eigen::Vector2d> camera_px;  ///< same order as ids; OpenCV convention (integer = pixel centre)
  /// The camera image the points were found in (make_calibration_view checks the decode against it).
  cv::Size image_size;
};

/// The board points of the tags detected in one frame of image_size: the corners of each detection
/// whose id is a tag of `board` (board_from_tag_map), id 4 * tag_id + k. apriltag::Detection
/// corners are already in OpenCV's convention and apriltag order. Detections of ids not on the
/// board, or of another family than board.family (when both are set), are ignored; a tag id detected twice is dropped
/// altogether (it cannot be told which is the board's). insufficient_data "board not in view: no tag of <board>
/// detected" when none is left; invalid_input for an empty image_size or a non-finite corner.
BoardDetection board_points_from_tags(const BoardModel& board, const std::vector<apriltag::Detection>& detections,
                                      cv::Size image_size);

/// The inner corners of a checkerboard (checkerboard_board ids) in a mono8 frame:
/// cv::findChessboardCorners (adaptive threshold, normalised image, fast check) then cv::cornerSubPix (window
/// 11 x 11 px, smaller when the squares are under ~12 px so it stays inside one square). OpenCV orders the corners row
/// by row but may start at either end of the board (its 180 deg symmetry); the order is made the printed one by taking
/// as id 0 the end that is nearer the image's top-left (smaller x + y), which holds while the board is upright within
/// +-45 deg in the image. invalid_input: empty or not CV_8UC1, or fewer than 2 x 2 inner corners;
/// insufficient_data: the board is not found (absent, partly out of view, blurred).
BoardDetection detect_checkerboard(const cv::Mat& mono8, int inner_cols, int inner_rows);

}  // namespace mpar::calibration
