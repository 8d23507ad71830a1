// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/calibration_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mpar/calibration/calibration_files.hpp"

namespace mpar::calibration {

const cv::Vec3b kRmsChartCameraColour(180, 110, 30);
const cv::Vec3b kRmsChartProjectorColour(30, 140, 250);

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The shortest %g form that reads back to the same double; YAML's spellings of NaN and infinity.
std::string number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buffer[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

// A fixed-point figure for people.
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (c < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\x%02x", c);
      out += buffer;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string list(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + number(values[i]);
  return s + "]";
}

std::string vec(const Eigen::Vector3d& v) { return list({v.x(), v.y(), v.z()}); }

std::string boolean(bool b) { return b ? "true" : "false"; }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string view_name(const CalibrationReportInput& input, std::size_t i) {
  if (i < input.view_names.size() && !input.view_names[i].empty()) return input.view_names[i];
  return "view " + std::to_string(i);
}

int used_views(const RigCalibration& c) {
  return static_cast<int>(std::count_if(c.views.begin(), c.views.end(), [](const ViewResult& v) { return v.used; }));
}

const char* kDistortionNames[5] = {"k1", "k2", "p1", "p2", "k3"};

std::string device_yaml(const char* key, const DeviceIntrinsics& d, const DeviceIntrinsicsSigma& s) {
  auto entry = [](const char* name, double value, double sigma) {
    return std::string("  ") + name + ": {value: " + number(value) + ", sigma: " + number(sigma) + "}\n";
  };
  std::string y = std::string(key) + ":\n";
  y += "  width_px: " + std::to_string(d.width_px) + "\n  height_px: " + std::to_string(d.height_px) + "\n";
  y += entry("fx_px", d.K(0, 0), s.fx_px);
  y += entry("fy_px", d.K(1, 1), s.fy_px);
  y += entry("cx_px", d.K(0, 2), s.cx_px);
  y += entry("cy_px", d.K(1, 2), s.cy_px);
  y += "  distortion_model: plumb_bob\n";
  for (std::size_t i = 0; i < 5; ++i) y += entry(kDistortionNames[i], d.D[i], s.D[i]);
  return y;
}

std::string device_errors_yaml(const char* key, const DeviceErrors& e) {
  return std::string("  ") + key + ":\n    fx_percent: " + number(e.fx_percent) +
         "\n    fy_percent: " + number(e.fy_percent) + "\n    cx_px: " + number(e.cx_px) +
         "\n    cy_px: " + number(e.cy_px) + "\n    focal_percent_max_abs: " + number(e.focal_percent_max_abs) +
         "\n    principal_point_px_max_abs: " + number(e.principal_point_px_max_abs) + "\n";
}

std::string device_markdown(const char* title, const DeviceIntrinsics& d, const DeviceIntrinsicsSigma& s,
                            const DeviceIntrinsics* truth) {
  std::string m = std::string("### ") + title + " (" + std::to_string(d.width_px) + " × " +
                  std::to_string(d.height_px) + " px)\n\n";
  m += truth ? "| parameter | value | 1-sigma | truth | error |\n|---|---|---|---|---|\n"
             : "| parameter | value | 1-sigma |\n|---|---|---|\n";
  auto row = [&](const std::string& name, double value, double sigma, double truth_value, int decimals) {
    m += "| " + name + " | " + fixed(value, decimals) + " | " + fixed(sigma, decimals);
    if (truth) m += " | " + fixed(truth_value, decimals) + " | " + fixed(value - truth_value, decimals);
    m += " |\n";
  };
  const Eigen::Matrix3d Kt = truth ? truth->K : Eigen::Matrix3d::Zero();
  row("fx (px)", d.K(0, 0), s.fx_px, Kt(0, 0), 3);
  row("fy (px)", d.K(1, 1), s.fy_px, Kt(1, 1), 3);
  row("cx (px)", d.K(0, 2), s.cx_px, Kt(0, 2), 3);
  row("cy (px)", d.K(1, 2), s.cy_px, Kt(1, 2), 3);
  for (std::size_t i = 0; i < 5; ++i) row(kDistortionNames[i], d.D[i], s.D[i], truth ? truth->D[i] : 0.0, 6);
  if (truth) {
    const DeviceErrors e = device_errors(d, *truth);
    m += "\nFocal length error " + fixed(e.focal_percent_max_abs, 4) + " % (worst of fx, fy), principal point " +
         fixed(e.principal_point_px_max_abs, 3) + " px (worst of cx, cy).\n";
  }
  return m + "\n";
}

// A round upper bound of the chart's scale: 1, 2, 2.5 or 5 times a power of ten.
double nice_ceiling(double v) {
  if (!(v > 0.0) || !std::isfinite(v)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(v)));
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * decade >= v * (1.0 - 1e-12)) return m * decade;
  }
  return 10.0 * decade;
}

constexpr int kChartHeightPx = 360;
constexpr int kChartMarginBottomPx = 50;

}  // namespace

DeviceErrors device_errors(const DeviceIntrinsics& estimate, const DeviceIntrinsics& truth) {
  DeviceErrors e;
  e.fx_percent = 100.0 * (estimate.K(0, 0) / truth.K(0, 0) - 1.0);
  e.fy_percent = 100.0 * (estimate.K(1, 1) / truth.K(1, 1) - 1.0);
  e.cx_px = estimate.K(0, 2) - truth.K(0, 2);
  e.cy_px = estimate.K(1, 2) - truth.K(1, 2);
  e.focal_percent_max_abs = std::max(std::abs(e.fx_percent), std::abs(e.fy_percent));
  e.principal_point_px_max_abs = std::max(std::abs(e.cx_px), std::abs(e.cy_px));
  return e;
}

TransformErrors transform_errors(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  TransformErrors e;
  e.translation_mm = 1000.0 * (estimate.translation() - truth.translation());
  e.translation_norm_mm = e.translation_mm.norm();
  e.rotation_deg = kRadToDeg * Eigen::AngleAxisd(truth.linear().transpose() * estimate.linear()).angle();
  return e;
}

std::string calibration_report_yaml(const CalibrationReportInput& input) {
  std::string y;
  for (const auto& line : lines_of(input.header)) y += "# " + line + "\n";
  if (input.calibration == nullptr) {
    return y + "outcome: {code: invalid_input, detail: \"no calibration in the report input\"}\n";
  }
  const RigCalibration& c = *input.calibration;
  y += "outcome: {code: " + std::string(code_name(c.outcome.code)) + ", detail: " + quoted(c.outcome.detail) + "}\n";
  y += "board: " + quoted(input.board_name) + "\n";
  y += "views_total: " + std::to_string(c.views.size()) + "\nviews_used: " + std::to_string(used_views(c)) + "\n";
  y += "iterations: " + std::to_string(c.iterations) + "\nnormal_conditioning: " + number(c.normal_conditioning) + "\n";
  y += "rms_px: {camera: " + number(c.camera_rms_px) + ", projector: " + number(c.projector_rms_px) +
       ", overall: " + number(c.rms_px) + "}\n";
  y += "views:\n";
  for (std::size_t i = 0; i < c.views.size(); ++i) {
    const ViewResult& v = c.views[i];
    y += "  - {index: " + std::to_string(i) + ", name: " + quoted(view_name(input, i)) + ", used: " + boolean(v.used) +
         ", camera_points: " + std::to_string(v.camera_points) +
         ", projector_points: " + std::to_string(v.projector_points) + ", camera_rms_px: " + number(v.camera_rms_px) +
         ", projector_rms_px: " + number(v.projector_rms_px) + "}\n";
  }
  if (c.views.empty()) y.replace(y.size() - 1, 1, " []\n");
  y += device_yaml("camera", c.camera, c.camera_sigma);
  y += device_yaml("projector", c.projector, c.projector_sigma);
  const Eigen::Quaterniond q(c.T_camera_projector.linear());
  const Eigen::AngleAxisd aa(c.T_camera_projector.linear());
  y += "T_camera_projector:\n";
  y += "  parent_frame: camera_optical_frame\n  child_frame: projector_optical_frame\n";
  y += "  translation_m: " + vec(c.T_camera_projector.translation()) + "\n";
  y += "  translation_sigma_m: " + vec(c.translation_sigma_m) + "\n";
  y += "  rotation_xyzw: " + list({q.x(), q.y(), q.z(), q.w()}) + "\n";
  y += "  rotation_vector_rad: " + vec(aa.angle() * aa.axis()) + "\n";
  y += "  rotation_vector_sigma_rad: " + vec(c.rotation_sigma_rad) + "\n";
  y += "  rotation_sigma_deg: " + number(kRadToDeg * c.rotation_sigma_rad.norm()) + "\n";
  if (input.coverage != nullptr) {
    const Coverage& cov = *input.coverage;
    y += "coverage:\n";
    y += "  views: " + std::to_string(cov.views()) + "\n";
    y += "  grid: [" + std::to_string(cov.settings().grid_cols) + ", " + std::to_string(cov.settings().grid_rows) +
         "]\n";
    y += "  camera: " + number(cov.camera_coverage()) + "\n  projector: " + number(cov.projector_coverage()) + "\n";
    y += "  tilt_spread_about_vertical_deg: " + number(cov.tilt_spread_about_vertical_deg()) + "\n";
    y += "  tilt_spread_about_horizontal_deg: " + number(cov.tilt_spread_about_horizontal_deg()) + "\n";
    y += "  enough: " + boolean(cov.enough()) + "\n";
    y += "  next_need: " + std::string(coverage_need_name(cov.next_need())) + "\n";
    y += "  guidance: " + quoted(cov.guidance()) + "\n";
  } else {
    y += "coverage: null\n";
  }
  if (input.check != nullptr) {
    const CalibrationCheck& k = *input.check;
    y += "check:\n  outcome: {code: " + std::string(code_name(k.outcome.code)) +
         ", detail: " + quoted(k.outcome.detail) + "}\n";
    y += "  views_used: " + std::to_string(k.views_used) + "\n  camera_rms_px: " + number(k.camera_rms_px) +
         "\n  projector_rms_px: " + number(k.projector_rms_px) + "\n  recalibrate: " + boolean(k.recalibrate) +
         "\n  advice: " + quoted(k.advice) + "\n  views:";
    y += k.views.empty() ? " []\n" : "\n";
    for (const ViewCheck& v : k.views) {
      y += "    - {code: " + std::string(code_name(v.outcome.code)) + ", points: " + std::to_string(v.points) +
           ", projector_points: " + std::to_string(v.projector_points) + ", camera_rms_px: " + number(v.camera_rms_px) +
           ", projector_rms_px: " + number(v.projector_rms_px) + "}\n";
    }
  }
  if (input.camera_truth || input.projector_truth || input.T_camera_projector_truth) {
    y += "errors_vs_truth:\n";
    if (input.camera_truth) y += device_errors_yaml("camera", device_errors(c.camera, *input.camera_truth));
    if (input.projector_truth) y += device_errors_yaml("projector", device_errors(c.projector, *input.projector_truth));
    if (input.T_camera_projector_truth) {
      const TransformErrors e = transform_errors(c.T_camera_projector, *input.T_camera_projector_truth);
      y += "  T_camera_projector:\n    translation_mm: " + number(e.translation_norm_mm) +
           "\n    translation_error_mm: " + vec(e.translation_mm) + "\n    rotation_deg: " + number(e.rotation_deg) +
           "\n";
    }
  }
  return y;
}

std::string calibration_report_markdown(const CalibrationReportInput& input) {
  std::string m = "# Rig calibration report\n\n";
  if (!input.header.empty()) {
    for (const auto& line : lines_of(input.header)) m += line + "  \n";
    m += "\n";
  }
  if (input.calibration == nullptr) return m + "No calibration in the report input (invalid_input).\n";
  const RigCalibration& c = *input.calibration;
  m += "Outcome: **" + std::string(code_name(c.outcome.code)) + "**";
  if (!c.outcome.detail.empty()) m += ": " + c.outcome.detail;
  m += c.outcome.ok() ? "\n\n" : " (this calibration must not be written)\n\n";
  m += "## Summary\n\n| item | value |\n|---|---|\n";
  if (!input.board_name.empty()) m += "| board | " + input.board_name + " |\n";
  m += "| views used | " + std::to_string(used_views(c)) + " of " + std::to_string(c.views.size()) + " |\n";
  m += "| camera RMS | " + fixed(c.camera_rms_px, 4) + " px |\n";
  m += "| projector RMS | " + fixed(c.projector_rms_px, 4) + " px |\n";
  m += "| overall RMS | " + fixed(c.rms_px, 4) + " px |\n";
  m += "| iterations | " + std::to_string(c.iterations) + " |\n";
  char conditioning[32];
  std::snprintf(conditioning, sizeof(conditioning), "%.3g", c.normal_conditioning);
  m += "| normal-matrix conditioning | " + std::string(conditioning) + " |\n\n";

  m += "## Per view\n\n![per-view RMS](per_view_rms.png)\n\n";
  m += "| # | name | used | camera points | projector points | camera RMS (px) | projector RMS (px) |\n";
  m += "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < c.views.size(); ++i) {
    const ViewResult& v = c.views[i];
    m += "| " + std::to_string(i) + " | " + view_name(input, i) + " | " + (v.used ? "yes" : "no") + " | " +
         std::to_string(v.camera_points) + " | " + std::to_string(v.projector_points) + " | " +
         (v.used ? fixed(v.camera_rms_px, 4) : "–") + " | " + (v.used ? fixed(v.projector_rms_px, 4) : "–") + " |\n";
  }
  m += "\n## Intrinsics (plumb_bob)\n\n";
  m += device_markdown("Camera", c.camera, c.camera_sigma, input.camera_truth);
  m += device_markdown("Projector", c.projector, c.projector_sigma, input.projector_truth);

  m += "## T_camera_projector (projector optical frame → camera optical frame)\n\n";
  const Eigen::Vector3d t_mm = 1000.0 * c.T_camera_projector.translation();
  const Eigen::Vector3d s_mm = 1000.0 * c.translation_sigma_m;
  const Eigen::AngleAxisd aa(c.T_camera_projector.linear());
  const Eigen::Vector3d r_deg = kRadToDeg * aa.angle() * aa.axis();
  const Eigen::Vector3d rs_deg = kRadToDeg * c.rotation_sigma_rad;
  m += "| axis | translation (mm) | 1-sigma (mm) | rotation vector (deg) | 1-sigma (deg) |\n|---|---|---|---|---|\n";
  for (int i = 0; i < 3; ++i) {
    m += std::string("| ") + "xyz"[i] + " | " + fixed(t_mm[i], 3) + " | " + fixed(s_mm[i], 3) + " | " +
         fixed(r_deg[i], 4) + " | " + fixed(rs_deg[i], 4) + " |\n";
  }
  if (input.T_camera_projector_truth) {
    const TransformErrors e = transform_errors(c.T_camera_projector, *input.T_camera_projector_truth);
    m += "\nError vs truth: " + fixed(e.translation_norm_mm, 3) + " mm (" + fixed(e.translation_mm.x(), 3) + ", " +
         fixed(e.translation_mm.y(), 3) + ", " + fixed(e.translation_mm.z(), 3) + "), " + fixed(e.rotation_deg, 4) +
         " deg.\n";
  }
  if (input.check != nullptr) {
    const CalibrationCheck& k = *input.check;
    m += "\n## The files already there, on these views\n\n";
    m += "Check: **" + std::string(code_name(k.outcome.code)) + "**" +
         (k.outcome.detail.empty() ? "" : ": " + k.outcome.detail) + "\n\n";
    m += "| item | value |\n|---|---|\n| views used | " + std::to_string(k.views_used) + " of " +
         std::to_string(k.views.size()) + " |\n| camera RMS | " + fixed(k.camera_rms_px, 4) +
         " px |\n| projector RMS | " + fixed(k.projector_rms_px, 4) + " px |\n| recalibrate | " +
         (k.recalibrate ? "yes" : "no") + " |\n\n";
    if (!k.advice.empty()) m += k.advice + "\n";
  }
  m += "\n## Coverage\n\n";
  if (input.coverage == nullptr) return m + "Not recorded.\n";
  const Coverage& cov = *input.coverage;
  m += "| item | value |\n|---|---|\n";
  m += "| views | " + std::to_string(cov.views()) + " |\n";
  m += "| camera cells covered | " + fixed(100.0 * cov.camera_coverage(), 1) + " % (" +
       std::to_string(cov.settings().grid_cols) + " × " + std::to_string(cov.settings().grid_rows) + " grid) |\n";
  m += "| projector cells covered | " + fixed(100.0 * cov.projector_coverage(), 1) + " % |\n";
  m += "| tilt spread about the vertical axis | " + fixed(cov.tilt_spread_about_vertical_deg(), 1) + " deg |\n";
  m += "| tilt spread about the horizontal axis | " + fixed(cov.tilt_spread_about_horizontal_deg(), 1) + " deg |\n";
  m += "| enough | " + std::string(cov.enough() ? "yes" : "no") + " |\n\n";
  m += cov.guidance() + "\n\n";
  m += "Camera: ![camera coverage](coverage_camera.png)\n\nProjector: ![projector coverage](coverage_projector.png)\n";
  return m;
}

cv::Size per_view_rms_chart_size(int views) {
  const RmsChartLayout layout;
  return cv::Size(std::max(480, layout.left_px + layout.slot_px * std::max(views, 1) + 30), kChartHeightPx);
}

RmsChartLayout per_view_rms_chart_layout(const RigCalibration& calibration) {
  RmsChartLayout layout;
  layout.bottom_px = kChartHeightPx - kChartMarginBottomPx;
  double worst = 0.0;
  for (const auto& v : calibration.views) {
    if (!v.used) continue;
    if (std::isfinite(v.camera_rms_px)) worst = std::max(worst, v.camera_rms_px);
    if (std::isfinite(v.projector_rms_px)) worst = std::max(worst, v.projector_rms_px);
  }
  layout.scale_max_px = nice_ceiling(worst > 0.0 ? 1.05 * worst : 1.0);
  return layout;
}

cv::Mat per_view_rms_chart(const RigCalibration& calibration) {
  const int n = static_cast<int>(calibration.views.size());
  const cv::Size size = per_view_rms_chart_size(n);
  const RmsChartLayout layout = per_view_rms_chart_layout(calibration);
  cv::Mat image(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grid(220, 220, 220), grey(150, 150, 150);
  const int right = size.width - 20;
  const double px_per_unit = (layout.bottom_px - layout.top_px) / layout.scale_max_px;
  // Horizontal grid and labels at fifths of the scale.
  for (int k = 0; k <= 5; ++k) {
    const double value = layout.scale_max_px * k / 5.0;
    const int y = layout.bottom_px - static_cast<int>(std::lround(value * px_per_unit));
    if (k > 0) cv::line(image, {layout.left_px, y}, {right, y}, grid, 1, cv::LINE_8);
    char label[32];
    std::snprintf(label, sizeof(label), "%.3g", value);
    cv::putText(image, label, {8, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  cv::putText(image, "RMS px", {8, layout.top_px - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  // Legend.
  const cv::Scalar camera(kRmsChartCameraColour[0], kRmsChartCameraColour[1], kRmsChartCameraColour[2]);
  const cv::Scalar projector(kRmsChartProjectorColour[0], kRmsChartProjectorColour[1], kRmsChartProjectorColour[2]);
  cv::rectangle(image, cv::Rect(layout.left_px + 80, 10, 12, 12), camera, cv::FILLED);
  cv::putText(image, "camera", {layout.left_px + 96, 21}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  cv::rectangle(image, cv::Rect(layout.left_px + 170, 10, 12, 12), projector, cv::FILLED);
  cv::putText(image, "projector", {layout.left_px + 186, 21}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  // Bars; a bar's top is clipped at the scale (cannot happen with the scale from the same views).
  const int step = std::max(1, n / 20);  // at most ~20 x labels
  for (int i = 0; i < n; ++i) {
    const ViewResult& v = calibration.views[static_cast<std::size_t>(i)];
    const int slot_x = layout.left_px + i * layout.slot_px;
    const int x0 = slot_x + (layout.slot_px - 2 * layout.bar_px) / 2;
    if (v.used) {
      for (int b = 0; b < 2; ++b) {
        const double rms = b == 0 ? v.camera_rms_px : v.projector_rms_px;
        if (!std::isfinite(rms) || rms <= 0.0) continue;
        const int h = std::min(layout.bottom_px - layout.top_px, static_cast<int>(std::lround(rms * px_per_unit)));
        if (h <= 0) continue;
        cv::rectangle(image, cv::Rect(x0 + b * layout.bar_px, layout.bottom_px - h, layout.bar_px, h),
                      b == 0 ? camera : projector, cv::FILLED);
      }
    } else {
      const cv::Point c(slot_x + layout.slot_px / 2, layout.bottom_px - 10);
      cv::line(image, c + cv::Point(-6, -6), c + cv::Point(6, 6), grey, 2, cv::LINE_8);
      cv::line(image, c + cv::Point(-6, 6), c + cv::Point(6, -6), grey, 2, cv::LINE_8);
    }
    if (i % step == 0) {
      cv::putText(image, std::to_string(i), {slot_x + layout.slot_px / 2 - 6, layout.bottom_px + 18},
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
    }
  }
  cv::line(image, {layout.left_px, layout.top_px}, {layout.left_px, layout.bottom_px}, black, 1, cv::LINE_8);
  cv::line(image, {layout.left_px, layout.bottom_px}, {right, layout.bottom_px}, black, 1, cv::LINE_8);
  cv::putText(image, "view", {right - 40, layout.bottom_px + 38}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
              cv::LINE_AA);
  return image;
}

Outcome write_calibration_report(const std::string& dir, const CalibrationReportInput& input) {
  if (input.calibration == nullptr) {
    return Outcome::failure(Code::invalid_input, "calibration report: no calibration given, nothing written");
  }
  if (dir.empty()) return Outcome::failure(Code::invalid_input, "calibration report: empty folder name");
  try {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir)) {
      return Outcome::failure(Code::internal_error, "calibration report folder " + dir + " cannot be made: " +
                                                        (ec ? ec.message() : std::string("not a folder")));
    }
    const std::string base = dir.back() == '/' ? dir : dir + "/";
    auto write = [&](const std::string& name, const std::string& bytes) {
      Outcome o = write_file_atomically(base + name, bytes);
      if (!o.ok()) o = Outcome::failure(Code::internal_error, "calibration report " + base + name + ": " + o.detail);
      return o;
    };
    auto write_png = [&](const std::string& name, const cv::Mat& image) {
      std::vector<unsigned char> png;
      if (image.empty() || !cv::imencode(".png", image, png)) {
        return Outcome::failure(Code::internal_error, "calibration report " + base + name + ": PNG encoding failed");
      }
      return write(name, std::string(png.begin(), png.end()));
    };
    if (Outcome o = write("report.yaml", calibration_report_yaml(input)); !o.ok()) return o;
    if (Outcome o = write("report.md", calibration_report_markdown(input)); !o.ok()) return o;
    if (Outcome o = write_png("per_view_rms.png", per_view_rms_chart(*input.calibration)); !o.ok()) return o;
    if (input.coverage != nullptr) {
      if (Outcome o = write_png("coverage_camera.png", input.coverage->camera_image()); !o.ok()) return o;
      if (Outcome o = write_png("coverage_projector.png", input.coverage->projector_image()); !o.ok()) return o;
    }
    return Outcome::success();
  } catch (const std::exception& e) {
    return Outcome::failure(Code::internal_error, "calibration report in " + dir + ": " + e.what());
  } catch (...) {
    return Outcome::failure(Code::internal_error, "calibration report in " + dir + ": unknown exception");
  }
}

}  // namespace mpar::calibration
