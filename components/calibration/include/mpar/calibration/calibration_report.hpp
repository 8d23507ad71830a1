// SPDX-License-Identifier: Apache-2.0
#pragma once

// The calibration report: what was solved and how good it is, for machines (report.yaml) and
// people (report.md), with the coverage images of camera and projector and a chart of the per-view
// reprojection errors. Written next to the calibration files, atomically. Middleware-free.

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <mpar/calibration/calibration_check.hpp>
#include <mpar/calibration/coverage.hpp>
#include <mpar/calibration/rig_solver.hpp>
#include <mpar/outcome/outcome.hpp>

namespace mpar::calibration {

/// Everything a report is made of. Pointers are not owned and must outlive the call.
struct CalibrationReportInput {
  const RigCalibration* calibration = nullptr;  ///< required: the solve, whatever its outcome
  const Coverage* coverage = nullptr;           ///< optional: coverage section and images
  /// Names of the views, same order as calibration->views (e.g. capture file names); missing or
  /// empty names are written as "view <index>".
  std::vector<std::string> view_names;
  std::string board_name;  ///< e.g. "tag poster (params/tag_map_wall.yaml)"
  /// Lines written first (YAML comments, markdown paragraph): tool, date, rig, command line.
  std::string header;
  /// Optional truth (the simulator's calibration) for the errors section: each given one adds
  /// its errors (focal %, principal point px, T_camera_projector mm / deg).
  const DeviceIntrinsics* camera_truth = nullptr;
  const DeviceIntrinsics* projector_truth = nullptr;
  const Eigen::Isometry3d* T_camera_projector_truth = nullptr;
  /// Optional: the calibration files already there measured on this run's views
  /// (check_calibration), e.g. when deciding whether the new calibration replaces them.
  const CalibrationCheck* check = nullptr;
};

/// The errors of a calibration against the truth, estimate - truth.
struct DeviceErrors {
  double fx_percent = 0.0;  ///< 100 (fx / fx_truth - 1), signed
  double fy_percent = 0.0;
  double cx_px = 0.0;  ///< signed
  double cy_px = 0.0;
  double focal_percent_max_abs = 0.0;       ///< worst of |fx_percent|, |fy_percent|
  double principal_point_px_max_abs = 0.0;  ///< worst of |cx_px|, |cy_px|
};
DeviceErrors device_errors(const DeviceIntrinsics& estimate, const DeviceIntrinsics& truth);

/// Rig transform error: translation difference (mm, norm and per axis, estimate - truth) and the
/// angle of R_truthᵀ R_estimate (deg).
struct TransformErrors {
  Eigen::Vector3d translation_mm{0.0, 0.0, 0.0};
  double translation_norm_mm = 0.0;
  double rotation_deg = 0.0;
};
TransformErrors transform_errors(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth);

/// The machine-readable report (YAML, read back by yaml-cpp): outcome {code, detail}, board,
/// view counts, iterations, normal_conditioning, rms_px {camera, projector, overall}, views (per
/// view: index, name, used, point counts, camera_rms_px, projector_rms_px), camera and projector
/// (width_px, height_px, fx_px ... cy_px and k1 k2 p1 p2 k3 each as {value, sigma}),
/// T_camera_projector (translation_m, translation_sigma_m, rotation_xyzw, rotation_vector_sigma_rad,
/// rotation_sigma_deg), coverage (views, camera, projector fractions, tilt spreads, enough, next_need,
/// guidance; null without a coverage), check (outcome, views_used, camera_rms_px, projector_rms_px,
/// recalibrate, advice, per view outcome code and RMS; only when given) and, with truth,
/// errors_vs_truth. Numbers read back exactly;
/// NaN as .nan. A null calibration gives a report whose outcome is invalid_input.
std::string calibration_report_yaml(const CalibrationReportInput& input);

/// The same for people: markdown tables (summary, per-view errors, intrinsics value ± 1-sigma with
/// the truth and error when given, rig transform, coverage) and links to the images.
std::string calibration_report_markdown(const CalibrationReportInput& input);

/// The per-view RMS bar chart (BGR CV_8UC3): per view a camera bar (blue) and a projector bar
/// (orange) on a common px scale, unused views marked by a grey cross. Size
/// per_view_rms_chart_size(views).
cv::Mat per_view_rms_chart(const RigCalibration& calibration);
cv::Size per_view_rms_chart_size(int views);

/// Colours and layout of the chart, for a reader (and the test) that checks bar heights.
struct RmsChartLayout {
  int left_px = 70;         ///< x of the y axis
  int top_px = 40;          ///< y of the chart area's top (the scale's maximum)
  int bottom_px = 0;        ///< y of the x axis (RMS 0)
  int slot_px = 36;         ///< width per view
  int bar_px = 14;          ///< width of each of the two bars
  double scale_max_px = 0;  ///< RMS at top_px
};
RmsChartLayout per_view_rms_chart_layout(const RigCalibration& calibration);
extern const cv::Vec3b kRmsChartCameraColour;
extern const cv::Vec3b kRmsChartProjectorColour;

/// Writes report.yaml, report.md, coverage_camera.png, coverage_projector.png (when a coverage is
/// given) and per_view_rms.png into `dir` (created if missing), each atomically
/// (write_file_atomically, previous file kept as .bak). ok; invalid_input for a null calibration
/// (nothing written); internal_error naming the folder or file when the folder cannot be made or a
/// file cannot be encoded or written (the files before it are written, none is half-written).
/// Never throws.
Outcome write_calibration_report(const std::string& dir, const CalibrationReportInput& input);

}  // namespace mpar::calibration
