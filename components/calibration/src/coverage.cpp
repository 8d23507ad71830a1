// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/coverage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace mpar::calibration {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

const cv::Vec3b kCoveredCell(64, 64, 64);
const cv::Vec3b kUncoveredCell(0, 0, 96);
const cv::Vec3b kGridLine(128, 128, 128);

std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.0f %%", 100.0 * fraction);
  return buffer;
}

std::string degrees(double deg) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.0f deg", deg);
  return buffer;
}

bool finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

bool inside(const Eigen::Vector2d& p, int width_px, int height_px) {
  // OpenCV's convention: pixel x covers [x - 0.5, x + 0.5), so the image spans [-0.5, w - 0.5).
  return finite(p) && p.x() >= -0.5 && p.y() >= -0.5 && p.x() < width_px - 0.5 && p.y() < height_px - 0.5;
}

// The board's points in the camera and projector images, those inside the images only.
struct ViewPoints {
  std::vector<Eigen::Vector2d> camera_px;
  std::vector<Eigen::Vector2d> projector_px;
};

ViewPoints points_of(const CalibrationView& view, int cw, int ch, int pw, int ph) {
  ViewPoints out;
  for (const auto& o : view.points) {
    if (o.camera_px && inside(*o.camera_px, cw, ch)) out.camera_px.push_back(*o.camera_px);
    if (o.projector_px && inside(*o.projector_px, pw, ph)) out.projector_px.push_back(*o.projector_px);
  }
  return out;
}

// Tilt of a board normal (camera frame, z > 0) about the image's vertical (y) or horizontal (x)
// axis: turning the board about y moves its normal along x, and vice versa.
double tilt_deg(const Eigen::Vector3d& n, bool about_vertical) {
  return kRadToDeg * std::atan2(about_vertical ? n.x() : n.y(), n.z());
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return kRadToDeg * std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

const params::Table<CoverageSettings>& coverage_parameters() {
  using S = CoverageSettings;
  static const params::Table<S> table = {
      params::field("grid_cols", &S::grid_cols, "",
                    "cells across the camera and projector images: finer map, more views")
          .range(1, 100),
      params::field("grid_rows", &S::grid_rows, "", "cells down the camera and projector images").range(1, 100),
      params::field("min_camera_coverage", &S::min_camera_coverage, "",
                    "fraction of camera cells with board points needed: distortion constrained to the borders, more "
                    "views")
          .range(0.0, 1.0),
      params::field("min_projector_coverage", &S::min_projector_coverage, "",
                    "fraction of projector cells with board points needed")
          .range(0.0, 1.0),
      params::field("min_views", &S::min_views, "", "usable views needed (at least the rig solver's min_views)")
          .range(1, 100000),
      params::field("min_tilt_spread_deg", &S::min_tilt_spread_deg, "deg",
                    "spread of the board tilt needed about each image axis: lower leaves the focal lengths looser")
          .range(0.0, 90.0),
      params::field("min_new_cells", &S::min_new_cells, "",
                    "new cells (camera + projector) with which a view adds coverage")
          .range(0, 20000),
      params::field("min_new_tilt_deg", &S::min_new_tilt_deg, "deg",
                    "board-normal angle to every earlier view with which a view adds coverage")
          .range(0.0, 90.0),
      params::field("min_points_per_view", &S::min_points_per_view, "",
                    "points a view needs in camera and projector to count (as the rig solver's)")
          .range(1, 1000000),
      params::field("min_points_per_cell", &S::min_points_per_cell, "",
                    "points (over all views) a cell needs to be covered")
          .range(1, 1000000),
  };
  return table;
}

void CoverageSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(coverage_parameters(), *this);
  // A view can never reach more new cells than both grids hold: no view would add coverage by
  // cells, and only tilt would count.
  if (grid_cols >= 1 && grid_rows >= 1 && min_new_cells > 2 * grid_cols * grid_rows) {
    errors.push_back("min_new_cells = " + params::to_string(static_cast<std::int64_t>(min_new_cells)) +
                     ": must be <= 2 x grid_cols x grid_rows (" +
                     params::to_string(static_cast<std::int64_t>(2 * grid_cols * grid_rows)) + ")");
  }
  params::throw_if_any(source.empty() ? "coverage settings" : source, errors);
}

const char* coverage_need_name(CoverageNeed need) {
  switch (need) {
    case CoverageNeed::none: return "none";
    case CoverageNeed::first_view: return "first_view";
    case CoverageNeed::tilt_about_vertical: return "tilt_about_vertical";
    case CoverageNeed::tilt_about_horizontal: return "tilt_about_horizontal";
    case CoverageNeed::camera_coverage: return "camera_coverage";
    case CoverageNeed::projector_coverage: return "projector_coverage";
    case CoverageNeed::more_views: return "more_views";
  }
  return "unknown";
}

cv::Vec3b coverage_view_colour(int view_index) {
  // Hue by the bit-reversed index (van der Corput: 0, 1/2, 1/4, 3/4, 1/8, ...) of OpenCV's 180:
  // each new view halves the largest gap between the hues used so far.
  double fraction = 0.0;
  double bit = 0.5;
  for (unsigned i = static_cast<unsigned>(view_index < 0 ? -view_index : view_index); i != 0; i >>= 1, bit /= 2) {
    if (i & 1u) fraction += bit;
  }
  const int hue = static_cast<int>(180.0 * fraction) % 180;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 255, 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

Coverage::Coverage(CoverageSettings settings, int camera_width_px, int camera_height_px, int projector_width_px,
                   int projector_height_px)
    : settings_(settings) {
  settings_.validate();
  if (camera_width_px <= 0 || camera_height_px <= 0 || projector_width_px <= 0 || projector_height_px <= 0) {
    throw std::invalid_argument("coverage: image sizes must be > 0 (camera " + std::to_string(camera_width_px) + "x" +
                                std::to_string(camera_height_px) + ", projector " + std::to_string(projector_width_px) +
                                "x" + std::to_string(projector_height_px) + ")");
  }
  const auto cells = static_cast<std::size_t>(settings_.grid_cols * settings_.grid_rows);
  camera_ = Grid{camera_width_px, camera_height_px, std::vector<int>(cells, 0)};
  projector_ = Grid{projector_width_px, projector_height_px, std::vector<int>(cells, 0)};
}

void Coverage::set_camera_model(const Eigen::Matrix3d& K) { camera_K_ = K; }

void Coverage::set_projector_model(const Eigen::Matrix3d& K_projector, const Eigen::Isometry3d& T_camera_projector) {
  projector_K_ = K_projector;
  T_camera_projector_ = T_camera_projector;
}

int Coverage::cell_of(const Grid& grid, const Eigen::Vector2d& px) const {
  if (!inside(px, grid.width_px, grid.height_px)) return -1;
  const int col = std::min(settings_.grid_cols - 1,
                           static_cast<int>(std::floor((px.x() + 0.5) * settings_.grid_cols / grid.width_px)));
  const int row = std::min(settings_.grid_rows - 1,
                           static_cast<int>(std::floor((px.y() + 0.5) * settings_.grid_rows / grid.height_px)));
  return row * settings_.grid_cols + col;
}

int Coverage::covered_cells(const Grid& grid) const {
  return static_cast<int>(std::count_if(grid.points_per_cell.begin(), grid.points_per_cell.end(),
                                        [&](int n) { return n >= settings_.min_points_per_cell; }));
}

int Coverage::new_cells(const Grid& grid, const std::vector<Eigen::Vector2d>& points) const {
  std::vector<int> counts = grid.points_per_cell;
  for (const auto& p : points) {
    const int cell = cell_of(grid, p);
    if (cell >= 0) ++counts[static_cast<std::size_t>(cell)];
  }
  int added = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] >= settings_.min_points_per_cell && grid.points_per_cell[i] < settings_.min_points_per_cell) {
      ++added;
    }
  }
  return added;
}

std::optional<Eigen::Isometry3d> Coverage::pose_of(const CalibrationView& view, const Eigen::Isometry3d* T) const {
  if (T != nullptr) return *T;
  if (!camera_K_) return std::nullopt;
  std::vector<cv::Point3d> board;
  std::vector<cv::Point2d> image;
  for (const auto& o : view.points) {
    if (!o.camera_px || !inside(*o.camera_px, camera_.width_px, camera_.height_px)) continue;
    if (!std::isfinite(o.board_m.x()) || !std::isfinite(o.board_m.y())) continue;
    board.emplace_back(o.board_m.x(), o.board_m.y(), 0.0);
    image.emplace_back(o.camera_px->x(), o.camera_px->y());
  }
  if (board.size() < 4) return std::nullopt;
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = (*camera_K_)(r, c);
  cv::Mat rvec, tvec;
  try {
    // IPPE: the planar-target PnP, no initial guess needed.
    if (!cv::solvePnP(board, image, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE)) return std::nullopt;
  } catch (const cv::Exception&) {
    return std::nullopt;  // collinear board points (e.g. board_m left unset) and the like: pose unknown
  }
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = R.at<double>(r, c);
    pose.translation()[r] = tvec.at<double>(r);
  }
  return pose;
}

std::optional<Eigen::Vector3d> Coverage::normal_of(const std::optional<Eigen::Isometry3d>& pose) {
  if (!pose) return std::nullopt;
  Eigen::Vector3d n = pose->linear().col(2);
  if (!std::isfinite(n.x()) || !std::isfinite(n.y()) || !std::isfinite(n.z()) || n.norm() < 1e-9) {
    return std::nullopt;
  }
  n.normalize();
  if (n.z() < 0.0) n = -n;  // the board's two faces are the same plane
  return n;
}

std::vector<Eigen::Vector2d> Coverage::predicted_projector_px(const CalibrationView& view,
                                                              const Eigen::Isometry3d& T_camera_board) const {
  std::vector<Eigen::Vector2d> out;
  const Eigen::Isometry3d T_projector_board = T_camera_projector_.inverse() * T_camera_board;
  for (const auto& o : view.points) {
    if (!o.camera_px) continue;  // only what the camera sees can be decoded
    const Eigen::Vector3d X = T_projector_board * o.board_m;
    if (!(X.z() > 0.0)) continue;
    const Eigen::Vector3d p = *projector_K_ * (X / X.z());
    const Eigen::Vector2d px(p.x(), p.y());
    if (inside(px, projector_.width_px, projector_.height_px)) out.push_back(px);
  }
  return out;
}

ViewNovelty Coverage::novelty(const CalibrationView& view, const Eigen::Isometry3d* T_camera_board_or_null) const {
  ViewNovelty v;
  ViewPoints points = points_of(view, camera_.width_px, camera_.height_px, projector_.width_px, projector_.height_px);
  const std::optional<Eigen::Isometry3d> pose = pose_of(view, T_camera_board_or_null);
  // A candidate before its patterns are shown has no projector points yet: they are predicted
  // through the projector model when there is one and the pose is known; otherwise it is judged by
  // its camera points and tilt alone (add() needs measured points in both).
  const bool projector_known = std::any_of(view.points.begin(), view.points.end(),
                                           [](const BoardObservation& o) { return o.projector_px.has_value(); });
  if (!projector_known && projector_K_ && pose) {
    points.projector_px = predicted_projector_px(view, *pose);
    v.projector_predicted = true;
  }
  v.camera_points = static_cast<int>(points.camera_px.size());
  v.projector_points = static_cast<int>(points.projector_px.size());
  v.usable = v.camera_points >= settings_.min_points_per_view &&
             (!(projector_known || v.projector_predicted) || v.projector_points >= settings_.min_points_per_view);
  v.new_camera_cells = new_cells(camera_, points.camera_px);
  v.new_projector_cells = new_cells(projector_, points.projector_px);
  v.tilt_from_nearest_deg = kNaN;
  v.tilt_about_vertical_deg = kNaN;
  v.tilt_about_horizontal_deg = kNaN;
  const std::optional<Eigen::Vector3d> n = normal_of(pose);
  if (n) {
    v.tilt_about_vertical_deg = tilt_deg(*n, true);
    v.tilt_about_horizontal_deg = tilt_deg(*n, false);
    for (const auto& earlier : views_) {
      if (!earlier.normal) continue;
      const double a = angle_deg(*n, *earlier.normal);
      if (!(a >= v.tilt_from_nearest_deg)) v.tilt_from_nearest_deg = a;  // also replaces the initial NaN
    }
  }
  const int cells = v.new_camera_cells + v.new_projector_cells;
  const bool new_tilt = std::isfinite(v.tilt_from_nearest_deg) && v.tilt_from_nearest_deg >= settings_.min_new_tilt_deg;
  v.adds_coverage = v.usable && (cells >= settings_.min_new_cells || new_tilt);

  char buffer[256];
  if (!v.usable) {
    const bool camera_short = v.camera_points < settings_.min_points_per_view;
    std::snprintf(buffer, sizeof(buffer), "not usable: %d camera and %d projector points of %d needed in each (%s)",
                  v.camera_points, v.projector_points, settings_.min_points_per_view,
                  camera_short ? "bring the board into the camera's view"
                  : v.projector_predicted
                      ? "predicted: the board is outside the projected area"
                      : "bring the board into the projected area, or check that the patterns decode");
  } else if (!v.adds_coverage) {
    std::snprintf(buffer, sizeof(buffer),
                  "adds nothing: %d new cells (%d needed) and %s from the nearest view (%s needed); choose another "
                  "position or tilt",
                  cells, settings_.min_new_cells,
                  std::isfinite(v.tilt_from_nearest_deg) ? degrees(v.tilt_from_nearest_deg).c_str() : "unknown tilt",
                  degrees(settings_.min_new_tilt_deg).c_str());
  } else {
    std::snprintf(buffer, sizeof(buffer), "adds %d camera and %d projector cells%s%s", v.new_camera_cells,
                  v.new_projector_cells, new_tilt ? ", a new tilt of " : "",
                  new_tilt ? (degrees(v.tilt_from_nearest_deg) + " from the nearest view").c_str() : "");
  }
  v.why = buffer;
  return v;
}

void Coverage::add(const CalibrationView& view, const Eigen::Isometry3d* T_camera_board_or_null) {
  ViewPoints points = points_of(view, camera_.width_px, camera_.height_px, projector_.width_px, projector_.height_px);
  const auto needed = static_cast<std::size_t>(settings_.min_points_per_view);
  if (points.camera_px.size() < needed || points.projector_px.size() < needed) return;
  for (const auto& p : points.camera_px) ++camera_.points_per_cell[static_cast<std::size_t>(cell_of(camera_, p))];
  for (const auto& p : points.projector_px) {
    ++projector_.points_per_cell[static_cast<std::size_t>(cell_of(projector_, p))];
  }
  ViewRecord record;
  record.camera_px = std::move(points.camera_px);
  record.projector_px = std::move(points.projector_px);
  record.normal = normal_of(pose_of(view, T_camera_board_or_null));
  views_.push_back(std::move(record));
}

double Coverage::camera_coverage() const {
  return static_cast<double>(covered_cells(camera_)) / static_cast<double>(camera_.points_per_cell.size());
}

double Coverage::projector_coverage() const {
  return static_cast<double>(covered_cells(projector_)) / static_cast<double>(projector_.points_per_cell.size());
}

int Coverage::views() const { return static_cast<int>(views_.size()); }

double Coverage::spread_deg(bool about_vertical) const {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  int known = 0;
  for (const auto& v : views_) {
    if (!v.normal) continue;
    const double t = tilt_deg(*v.normal, about_vertical);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
    ++known;
  }
  return known >= 2 ? hi - lo : 0.0;
}

double Coverage::tilt_spread_about_vertical_deg() const { return spread_deg(true); }
double Coverage::tilt_spread_about_horizontal_deg() const { return spread_deg(false); }

CoverageNeed Coverage::next_need() const {
  if (views_.empty()) return CoverageNeed::first_view;
  if (tilt_spread_about_vertical_deg() < settings_.min_tilt_spread_deg) return CoverageNeed::tilt_about_vertical;
  if (tilt_spread_about_horizontal_deg() < settings_.min_tilt_spread_deg) return CoverageNeed::tilt_about_horizontal;
  if (camera_coverage() < settings_.min_camera_coverage) return CoverageNeed::camera_coverage;
  if (projector_coverage() < settings_.min_projector_coverage) return CoverageNeed::projector_coverage;
  if (views() < settings_.min_views) return CoverageNeed::more_views;
  return CoverageNeed::none;
}

bool Coverage::enough() const { return next_need() == CoverageNeed::none; }

std::string Coverage::least_covered_region(const Grid& grid) const {
  // The image in thirds across and down; the third with the largest uncovered share of its cells.
  static const std::array<const char*, 9> kNames = {"upper-left",  "upper middle", "upper-right",
                                                    "middle left", "centre",       "middle right",
                                                    "lower-left",  "lower middle", "lower-right"};
  std::array<int, 9> cells{}, uncovered{};
  for (int r = 0; r < settings_.grid_rows; ++r) {
    for (int c = 0; c < settings_.grid_cols; ++c) {
      const int region = std::min(2, r * 3 / settings_.grid_rows) * 3 + std::min(2, c * 3 / settings_.grid_cols);
      ++cells[static_cast<std::size_t>(region)];
      if (grid.points_per_cell[static_cast<std::size_t>(r * settings_.grid_cols + c)] < settings_.min_points_per_cell) {
        ++uncovered[static_cast<std::size_t>(region)];
      }
    }
  }
  std::size_t best = 4;
  double best_share = -1.0;
  for (std::size_t i = 0; i < 9; ++i) {
    if (cells[i] == 0) continue;
    const double share = static_cast<double>(uncovered[i]) / cells[i];
    if (share > best_share) {
      best_share = share;
      best = i;
    }
  }
  return kNames[best];
}

std::string Coverage::guidance() const {
  const CoverageNeed need = next_need();
  const double spread_v = tilt_spread_about_vertical_deg();
  const double spread_h = tilt_spread_about_horizontal_deg();
  char summary[256];
  std::snprintf(summary, sizeof(summary),
                "%d views (%d needed), camera coverage %s (%s needed), projector %s (%s), tilt spread %s / %s (%s) "
                "about the vertical / horizontal axis",
                views(), settings_.min_views, percent(camera_coverage()).c_str(),
                percent(settings_.min_camera_coverage).c_str(), percent(projector_coverage()).c_str(),
                percent(settings_.min_projector_coverage).c_str(), degrees(spread_v).c_str(), degrees(spread_h).c_str(),
                degrees(settings_.min_tilt_spread_deg).c_str());
  const bool any_tilt = std::any_of(views_.begin(), views_.end(), [](const ViewRecord& v) { return v.normal; });
  std::string next;
  switch (need) {
    case CoverageNeed::none:
      return std::string("enough for a calibration: ") + summary + "; more varied views still tighten it";
    case CoverageNeed::first_view: return "no usable view yet: show the board to the camera inside the projected area";
    case CoverageNeed::tilt_about_vertical:
    case CoverageNeed::tilt_about_horizontal: {
      const bool vertical = need == CoverageNeed::tilt_about_vertical;
      const double spread = vertical ? spread_v : spread_h;
      if (!any_tilt) {
        next =
            "board tilt unknown (no board pose and no camera model): tilt the rig about its vertical and its "
            "horizontal axis between views";
      } else {
        next = std::string("tilt the rig about its ") +
               (vertical ? "vertical axis (turn it left or right)" : "horizontal axis (tip it up or down)") +
               " by about " + degrees(settings_.min_tilt_spread_deg - spread) + " beyond the views so far";
      }
      break;
    }
    case CoverageNeed::camera_coverage:
      next = "move so the board lands in the " + least_covered_region(camera_) + " of the camera image";
      break;
    case CoverageNeed::projector_coverage:
      next = "move so the board lands in the " + least_covered_region(projector_) + " of the projected image";
      break;
    case CoverageNeed::more_views: next = "add a view from a new position and tilt"; break;
  }
  return "next: " + next + " (" + summary + ")";
}

int Coverage::camera_point_radius_px() const { return std::max(2, camera_.width_px / 300); }
int Coverage::projector_point_radius_px() const { return std::max(2, projector_.width_px / 300); }

cv::Mat Coverage::draw(const Grid& grid, bool camera) const {
  cv::Mat image(grid.height_px, grid.width_px, CV_8UC3);
  // The same cell formula as cell_of, per pixel centre, so the drawn cells are the counted cells.
  std::vector<int> col_of(static_cast<std::size_t>(grid.width_px));
  std::vector<int> row_of(static_cast<std::size_t>(grid.height_px));
  for (int x = 0; x < grid.width_px; ++x) {
    col_of[static_cast<std::size_t>(x)] = std::min(
        settings_.grid_cols - 1, static_cast<int>(std::floor((x + 0.5) * settings_.grid_cols / grid.width_px)));
  }
  for (int y = 0; y < grid.height_px; ++y) {
    row_of[static_cast<std::size_t>(y)] = std::min(
        settings_.grid_rows - 1, static_cast<int>(std::floor((y + 0.5) * settings_.grid_rows / grid.height_px)));
  }
  for (int y = 0; y < grid.height_px; ++y) {
    auto* row = image.ptr<cv::Vec3b>(y);
    const int r = row_of[static_cast<std::size_t>(y)];
    const bool row_edge = y > 0 && row_of[static_cast<std::size_t>(y - 1)] != r;
    for (int x = 0; x < grid.width_px; ++x) {
      const int c = col_of[static_cast<std::size_t>(x)];
      const bool col_edge = x > 0 && col_of[static_cast<std::size_t>(x - 1)] != c;
      if (row_edge || col_edge) {
        row[x] = kGridLine;
      } else {
        const int n = grid.points_per_cell[static_cast<std::size_t>(r * settings_.grid_cols + c)];
        row[x] = n >= settings_.min_points_per_cell ? kCoveredCell : kUncoveredCell;
      }
    }
  }
  const int radius = camera ? camera_point_radius_px() : projector_point_radius_px();
  for (std::size_t i = 0; i < views_.size(); ++i) {
    const cv::Vec3b colour = coverage_view_colour(static_cast<int>(i));
    const auto& points = camera ? views_[i].camera_px : views_[i].projector_px;
    for (const auto& p : points) {
      const cv::Point centre(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
      cv::circle(image, centre, radius, cv::Scalar(colour[0], colour[1], colour[2]), cv::FILLED, cv::LINE_8);
    }
  }
  return image;
}

cv::Mat Coverage::camera_image() const { return draw(camera_, true); }
cv::Mat Coverage::projector_image() const { return draw(projector_, false); }

}  // namespace mpar::calibration
