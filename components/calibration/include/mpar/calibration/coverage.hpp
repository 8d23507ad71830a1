// SPDX-License-Identifier: Apache-2.0
#pragma once

// Coverage of a calibration session: which parts of the camera and projector images the board
// points have reached, and how far the board's tilt varies over the views. From it the tool tells
// the user whether a candidate view adds anything, what pose to try next, and when the views are
// enough for the rig solver (coverage of both images constrains distortion; tilt in two
// independent directions constrains the focal lengths, which fronto-parallel views leave free).
// Middleware-free (Eigen + OpenCV core).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/calibration/rig_solver.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::calibration {

/// When a view adds coverage and when the views are enough. Each comment says what it trades.
struct CoverageSettings {
  /// Cells the camera and the projector images are divided into, across and down. More: a finer
  /// map, so more views are needed for the same fraction.
  int grid_cols = 8;
  int grid_rows = 6;
  /// Fractions of the cells (0..1) that must hold board points for enough(). Higher: distortion
  /// better constrained towards the image borders, more views.
  double min_camera_coverage = 0.5;
  double min_projector_coverage = 0.5;
  /// Usable views needed for enough() (at least the solver's min_views).
  int min_views = 6;
  /// Spread of the board's tilt needed for enough(), deg, about each image axis separately (the
  /// largest minus the smallest tilt over the views). Lower: focal lengths less well constrained.
  double min_tilt_spread_deg = 20.0;
  /// A view adds coverage when it reaches at least this many new cells (camera + projector) ...
  int min_new_cells = 2;
  /// ... or when its board normal is at least this far from every earlier view's, deg.
  double min_new_tilt_deg = 10.0;
  /// Board points a view needs in the camera and in the projector to count at all (as the rig
  /// solver's min_points_per_view: a view it would not use adds nothing).
  int min_points_per_view = 10;
  /// Board points a cell needs (over all views) to be covered. Higher: a cell grazed by one point
  /// does not count.
  int min_points_per_cell = 1;

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// The parameter table of CoverageSettings: validate() and the README table come from it.
const params::Table<CoverageSettings>& coverage_parameters();

/// The next thing the session needs, most important first (the order guidance() checks them in).
enum class CoverageNeed : std::uint8_t {
  none,                   ///< enough()
  first_view,             ///< no usable view yet
  tilt_about_vertical,    ///< board tilt spread about the image's vertical axis below min_tilt_spread_deg
  tilt_about_horizontal,  ///< about the image's horizontal axis
  camera_coverage,        ///< camera cells covered below min_camera_coverage
  projector_coverage,     ///< projector cells covered below min_projector_coverage
  more_views,             ///< fewer than min_views usable views
};

/// "none", "first_view", "tilt_about_vertical", ... (the enumerator's name).
const char* coverage_need_name(CoverageNeed need);

/// What a candidate view would add to the views so far.
struct ViewNovelty {
  /// min_points_per_view points in the camera and in the projector; a candidate without any
  /// projector point (taken before its patterns are shown) needs them in the camera only, unless
  /// its projector points are predicted (then it needs as many of those).
  bool usable = false;
  /// projector_points and new_projector_cells are predicted through the projector model (a
  /// candidate without projector points, with a known pose), not measured.
  bool projector_predicted = false;
  int camera_points = 0;        ///< board points with a camera pixel inside the camera image
  int projector_points = 0;     ///< board points with a projector pixel inside the projector image
  int new_camera_cells = 0;     ///< cells it would newly cover in the camera image
  int new_projector_cells = 0;  ///< in the projector image
  /// Angle between its board normal and the nearest earlier view's, deg; NaN when its tilt is
  /// unknown (no pose given, no camera model) or no earlier view has a known tilt.
  double tilt_from_nearest_deg = 0.0;
  /// Its board tilt about the image's vertical (y) and horizontal (x) axes, deg (0 = the board
  /// faces the camera squarely); NaN when unknown.
  double tilt_about_vertical_deg = 0.0;
  double tilt_about_horizontal_deg = 0.0;
  /// usable and (new cells >= min_new_cells or tilt_from_nearest_deg >= min_new_tilt_deg).
  bool adds_coverage = false;
  std::string why;  ///< one line for the user: what it adds, or why it adds nothing
};

/// The coverage of the views added so far. Not thread-safe (one session at a time).
class Coverage {
 public:
  /// Throws std::invalid_argument for settings that break a rule or an image size <= 0.
  Coverage(CoverageSettings settings, int camera_width_px, int camera_height_px, int projector_width_px,
           int projector_height_px);

  /// A nominal camera matrix (e.g. the current calibration) with which a view's board tilt is
  /// estimated from its camera points (planar PnP, distortion ignored) when no pose is passed.
  /// Without it, views passed without a pose have an unknown tilt.
  void set_camera_model(const Eigen::Matrix3d& K);
  /// A nominal projector matrix and T_camera_projector (projector optical frame -> camera optical
  /// frame; e.g. the current calibration) with which a candidate view without projector points
  /// gets predicted ones (its camera-seen board points through its pose, distortion ignored), so
  /// novelty() counts its projector cells and refuses a board outside the projected area before
  /// the patterns are shown. Needs the view's pose (given, or from the camera model).
  void set_projector_model(const Eigen::Matrix3d& K_projector, const Eigen::Isometry3d& T_camera_projector);

  /// What `view` would add (new grid cells in camera and projector, its board tilt vs the views so
  /// far). A view without any projector point (a candidate before its patterns are shown) gets
  /// predicted ones with set_projector_model() and a known pose; otherwise it is judged by its
  /// camera points and tilt alone. The estimated pose and the prediction need the points'
  /// board_m. `T_camera_board_or_null`: the board pose in the camera optical frame
  /// when known (board z = 0 plane); null: estimated from the camera points with the camera model, if any.
  ViewNovelty novelty(const CalibrationView& view, const Eigen::Isometry3d* T_camera_board_or_null) const;
  /// Adds `view` to the coverage. A view that is not usable (fewer than min_points_per_view points
  /// in the camera or in the projector, as the solver would drop it) is ignored.
  void add(const CalibrationView& view, const Eigen::Isometry3d* T_camera_board_or_null);

  /// Fraction (0..1) of the grid cells with min_points_per_cell points, over all views.
  double camera_coverage() const;
  double projector_coverage() const;
  /// Usable views added.
  int views() const;
  /// Largest minus smallest board tilt over the views with a known tilt, deg (0 with fewer than
  /// two), about the image's vertical axis (turning the rig left/right) and its horizontal axis
  /// (up/down).
  double tilt_spread_about_vertical_deg() const;
  double tilt_spread_about_horizontal_deg() const;

  /// views >= min_views, both coverages >= their minimum and the tilt spread about both image
  /// axes >= min_tilt_spread_deg.
  bool enough() const;
  /// The first unmet condition of enough(), in the order of CoverageNeed.
  CoverageNeed next_need() const;
  /// One line for the user: what pose to try next for next_need(), then the figures, e.g. "next:
  /// tilt the rig about its vertical axis (turn it left or right) by about 16 deg beyond the views
  /// so far (3 views (6 needed), camera coverage 35 % (50 % needed), ...)" or "next: move so the
  /// board lands in the lower-left of the camera image (...)"; "enough for a calibration: ..."
  /// once enough().
  std::string guidance() const;

  /// Coverage images, BGR CV_8UC3 of the camera / projector size: covered cells dark grey,
  /// uncovered cells dark red, grid lines grey, and every view's points as filled discs in the
  /// view's colour (coverage_view_colour; later views drawn over earlier ones).
  cv::Mat camera_image() const;
  cv::Mat projector_image() const;

  const CoverageSettings& settings() const { return settings_; }
  /// Disc radius of the points in camera_image() / projector_image(), px (~1/300 of the width, >= 2).
  int camera_point_radius_px() const;
  int projector_point_radius_px() const;

 private:
  struct Grid {
    int width_px = 0;
    int height_px = 0;
    std::vector<int> points_per_cell;  // row-major, grid_rows x grid_cols
  };
  struct ViewRecord {
    std::vector<Eigen::Vector2d> camera_px;
    std::vector<Eigen::Vector2d> projector_px;
    std::optional<Eigen::Vector3d> normal;  // board normal in the camera frame, z > 0
  };

  int cell_of(const Grid& grid, const Eigen::Vector2d& px) const;  // -1 outside the image
  int covered_cells(const Grid& grid) const;
  int new_cells(const Grid& grid, const std::vector<Eigen::Vector2d>& points) const;
  std::optional<Eigen::Isometry3d> pose_of(const CalibrationView& view, const Eigen::Isometry3d* T) const;
  static std::optional<Eigen::Vector3d> normal_of(const std::optional<Eigen::Isometry3d>& pose);
  std::vector<Eigen::Vector2d> predicted_projector_px(const CalibrationView& view,
                                                      const Eigen::Isometry3d& T_camera_board) const;
  double spread_deg(bool about_vertical) const;
  cv::Mat draw(const Grid& grid, bool camera) const;
  std::string least_covered_region(const Grid& grid) const;

  CoverageSettings settings_;
  Grid camera_;
  Grid projector_;
  std::optional<Eigen::Matrix3d> camera_K_;
  std::optional<Eigen::Matrix3d> projector_K_;
  Eigen::Isometry3d T_camera_projector_ = Eigen::Isometry3d::Identity();
  std::vector<ViewRecord> views_;
};

/// The colour (BGR, fully saturated) view `view_index` is drawn in: each view's hue halves the
/// largest gap between the earlier ones (0, 1/2, 1/4, 3/4, 1/8 ... of the wheel), so early views
/// differ most. Never grey, so drawn points stand out from the grid.
cv::Vec3b coverage_view_colour(int view_index);

}  // namespace mpar::calibration
