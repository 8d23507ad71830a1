// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/calibration_check.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

namespace mpar::calibration {

namespace {

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// Positive size, finite positive focal lengths, finite principal point and distortion.
bool usable_intrinsics(const DeviceIntrinsics& d) {
  if (d.width_px <= 0 || d.height_px <= 0 || !d.K.allFinite()) return false;
  if (!(d.K(0, 0) > 0.0) || !(d.K(1, 1) > 0.0)) return false;
  for (double k : d.D) {
    if (!std::isfinite(k)) return false;
  }
  return true;
}

bool rigid(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0;
}

cv::Mat camera_matrix(const DeviceIntrinsics& d) {
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = d.K(r, c);
  }
  return K;
}

cv::Mat distortion(const DeviceIntrinsics& d) {
  cv::Mat D(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) D.at<double>(0, i) = d.D[static_cast<std::size_t>(i)];
  return D;
}

// Sum of squared distances between the projections of `board` at pose (R, t) and `observed`.
double squared_error_sum(const std::vector<cv::Point3d>& board, const std::vector<cv::Point2d>& observed,
                         const cv::Mat& rvec, const cv::Mat& tvec, const DeviceIntrinsics& device) {
  if (board.empty()) return 0.0;
  std::vector<cv::Point2d> predicted;
  cv::projectPoints(board, rvec, tvec, camera_matrix(device), distortion(device), predicted);
  double sum = 0.0;
  for (std::size_t i = 0; i < board.size(); ++i) {
    const cv::Point2d e = predicted[i] - observed[i];
    sum += e.dot(e);
  }
  return sum;
}

void to_rvec_tvec(const Eigen::Isometry3d& T, cv::Mat& rvec, cv::Mat& tvec) {
  const Eigen::AngleAxisd aa(T.linear());
  const Eigen::Vector3d r = aa.angle() * aa.axis();
  rvec = (cv::Mat_<double>(3, 1) << r.x(), r.y(), r.z());
  tvec = (cv::Mat_<double>(3, 1) << T.translation().x(), T.translation().y(), T.translation().z());
}

struct ViewSums {
  double camera_sq = 0.0;
  double projector_sq = 0.0;
};

ViewCheck check_view(const DeviceIntrinsics& camera, const DeviceIntrinsics& projector,
                     const Eigen::Isometry3d& T_projector_camera, const CalibrationView& view,
                     const CheckSettings& settings, ViewSums& sums) {
  ViewCheck out;
  std::vector<cv::Point3d> camera_board, projector_board;
  std::vector<cv::Point2d> camera_px, projector_px;
  for (const auto& o : view.points) {
    const bool finite = o.board_m.allFinite() && (!o.camera_px || o.camera_px->allFinite()) &&
                        (!o.projector_px || o.projector_px->allFinite());
    if (!finite) {
      out.outcome = Outcome::failure(Code::invalid_input, "board point " + std::to_string(o.id) + " is not finite");
      return out;
    }
    const cv::Point3d X(o.board_m.x(), o.board_m.y(), o.board_m.z());
    if (o.camera_px) {
      camera_board.push_back(X);
      camera_px.emplace_back(o.camera_px->x(), o.camera_px->y());
    }
    if (o.projector_px) {
      projector_board.push_back(X);
      projector_px.emplace_back(o.projector_px->x(), o.projector_px->y());
    }
  }
  out.points = static_cast<int>(camera_px.size());
  out.projector_points = static_cast<int>(projector_px.size());
  if (out.points < settings.min_points_per_view) {
    out.outcome = Outcome::failure(Code::insufficient_data, std::to_string(out.points) + " camera points, " +
                                                                std::to_string(settings.min_points_per_view) +
                                                                " needed for the board pose");
    return out;
  }
  cv::Mat rvec, tvec;
  bool solved = false;
  try {
    solved = cv::solvePnP(camera_board, camera_px, camera_matrix(camera), distortion(camera), rvec, tvec, false,
                          cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception& e) {
    out.outcome = Outcome::failure(Code::internal_error, std::string("solvePnP failed: ") + e.what());
    return out;
  }
  if (!solved || !cv::checkRange(rvec) || !cv::checkRange(tvec)) {
    out.outcome = Outcome::failure(Code::internal_error, "solvePnP found no board pose");
    return out;
  }
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.T_camera_board.linear()(r, c) = R.at<double>(r, c);
    out.T_camera_board.translation()(r) = tvec.at<double>(r);
  }
  const double camera_sq = squared_error_sum(camera_board, camera_px, rvec, tvec, camera);
  out.camera_rms_px = std::sqrt(camera_sq / out.points);
  if (out.projector_points < settings.min_points_per_view) {
    out.outcome = Outcome::failure(Code::insufficient_data,
                                   std::to_string(out.projector_points) + " projector points, " +
                                       std::to_string(settings.min_points_per_view) + " needed for the projector RMS");
    return out;
  }
  // The board in the projector frame through the rig transform being checked.
  cv::Mat rvec_p, tvec_p;
  to_rvec_tvec(T_projector_camera * out.T_camera_board, rvec_p, tvec_p);
  const double projector_sq = squared_error_sum(projector_board, projector_px, rvec_p, tvec_p, projector);
  out.projector_rms_px = std::sqrt(projector_sq / out.projector_points);
  sums.camera_sq += camera_sq;
  sums.projector_sq += projector_sq;
  return out;
}

}  // namespace

const params::Table<CheckSettings>& check_parameters() {
  using S = CheckSettings;
  static const params::Table<S> table = {
      params::field("recalibrate_projector_rms_px", &S::recalibrate_projector_rms_px, "px",
                    "projector RMS through the current calibration above which to recalibrate: lower catches "
                    "smaller drifts, noisy decodes trigger it")
          .above(0.0),
      params::field("recalibrate_camera_rms_px", &S::recalibrate_camera_rms_px, "px",
                    "camera RMS at the board pose above which to recalibrate (focus, zoom or lens moved)")
          .above(0.0),
      params::field("min_views", &S::min_views, "", "views with enough points needed for a verdict").range(1, 100000),
      params::field("min_points_per_view", &S::min_points_per_view, "",
                    "camera points for a view's board pose (solvePnP), and projector points for its projector RMS")
          .range(6, 1000000),
  };
  return table;
}

void CheckSettings::validate(const std::string& source) const {
  params::throw_if_any(source.empty() ? "calibration check settings" : source,
                       params::violations(check_parameters(), *this));
}

CalibrationCheck check_calibration(const DeviceIntrinsics& camera, const DeviceIntrinsics& projector,
                                   const Eigen::Isometry3d& T_camera_projector,
                                   const std::vector<CalibrationView>& views, const CheckSettings& settings) {
  settings.validate();
  CalibrationCheck out;
  if (!usable_intrinsics(camera) || !usable_intrinsics(projector)) {
    out.outcome =
        Outcome::failure(Code::invalid_input, std::string(usable_intrinsics(camera) ? "projector" : "camera") +
                                                  " intrinsics need a positive size, positive focal "
                                                  "lengths and finite values");
    return out;
  }
  if (!rigid(T_camera_projector)) {
    out.outcome = Outcome::failure(Code::invalid_input, "T_camera_projector is not a finite rigid transform");
    return out;
  }
  const Eigen::Isometry3d T_projector_camera = T_camera_projector.inverse();
  ViewSums sums;
  int camera_points = 0, projector_points = 0;
  std::string first_failure;
  for (std::size_t i = 0; i < views.size(); ++i) {
    ViewSums view_sums;
    ViewCheck v = check_view(camera, projector, T_projector_camera, views[i], settings, view_sums);
    if (v.outcome.ok()) {
      ++out.views_used;
      sums.camera_sq += view_sums.camera_sq;
      sums.projector_sq += view_sums.projector_sq;
      camera_points += v.points;
      projector_points += v.projector_points;
    } else if (first_failure.empty()) {
      first_failure = "view " + std::to_string(i) + ": " + v.outcome.to_string();
    }
    out.views.push_back(std::move(v));
  }
  if (out.views_used < settings.min_views) {
    out.outcome = Outcome::failure(Code::insufficient_data,
                                   std::to_string(out.views_used) + " of " + std::to_string(views.size()) +
                                       " views usable, " + std::to_string(settings.min_views) + " needed" +
                                       (first_failure.empty() ? std::string() : " (" + first_failure + ")"));
    out.advice = "no verdict: show the board to the camera inside the projected area and check again";
    return out;
  }
  out.camera_rms_px = std::sqrt(sums.camera_sq / camera_points);
  out.projector_rms_px = std::sqrt(sums.projector_sq / projector_points);
  const bool camera_off = out.camera_rms_px > settings.recalibrate_camera_rms_px;
  const bool projector_off = out.projector_rms_px > settings.recalibrate_projector_rms_px;
  out.recalibrate = camera_off || projector_off;
  const std::string figures =
      "camera RMS " + fixed(out.camera_rms_px, 3) + " px (limit " + fixed(settings.recalibrate_camera_rms_px, 2) +
      "), projector RMS " + fixed(out.projector_rms_px, 3) + " px (limit " +
      fixed(settings.recalibrate_projector_rms_px, 2) + ") over " + std::to_string(out.views_used) + " view(s)";
  if (camera_off) {
    // A camera that no longer fits its own intrinsics also spoils the board pose the projector
    // check rests on, so the projector figure means little until the camera is recalibrated.
    out.advice = "recalibrate: the camera no longer fits its intrinsics (focus, zoom or lens moved?); " + figures;
  } else if (projector_off) {
    out.advice =
        "recalibrate: the projector no longer fits its intrinsics and T_camera_projector (rig bumped, "
        "projector focus or zoom changed?); " +
        figures;
  } else {
    out.advice = "calibration holds: " + figures;
  }
  return out;
}

}  // namespace mpar::calibration
