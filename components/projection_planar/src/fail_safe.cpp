#include "mpar/projection_planar/fail_safe.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace mpar::projection_planar {

void FailSafeSettings::validate(const std::string& source) const {
  std::vector<std::string> errors;
  if (!std::isfinite(max_pose_age_s) || max_pose_age_s <= 0.0) errors.push_back("max_pose_age_s: must be finite and > 0");
  if (!std::isfinite(max_future_s) || max_future_s < 0.0) errors.push_back("max_future_s: must be finite and >= 0");
  if (!std::isfinite(min_content_depth_m) || min_content_depth_m <= 0.0) {
    errors.push_back("min_content_depth_m: must be finite and > 0");
  }
  if (!std::isfinite(max_content_depth_m) || !(max_content_depth_m > min_content_depth_m)) {
    errors.push_back("max_content_depth_m: must be finite and > min_content_depth_m");
  }
  if (fallback != "dark" && fallback != "marker") errors.push_back("fallback: '" + fallback + "' is not dark or marker");
  if (errors.empty()) return;
  std::ostringstream out;
  out << source << ": ";
  for (std::size_t i = 0; i < errors.size(); ++i) out << (i ? "; " : "") << errors[i];
  throw std::invalid_argument(out.str());
}

FailSafePolicy::FailSafePolicy(FailSafeSettings settings) : settings_(std::move(settings)) {
  settings_.validate();
  marker_ = settings_.fallback == "marker";
}

FailSafeDecision FailSafePolicy::decide(const PoseInput& pose, double now_s, double content_min_depth_m,
                                        double content_max_depth_m) const {
  FailSafeDecision d;
  std::ostringstream why;
  why.precision(3);
  if (!pose.valid) {
    d.reason = "no pose received";
    return d;
  }
  const double age = now_s - pose.stamp_s;
  if (!std::isfinite(age)) {
    d.reason = "non-finite pose stamp";
    return d;
  }
  if (age > settings_.max_pose_age_s) {
    why << "pose stale: " << age << " s > max_pose_age_s " << settings_.max_pose_age_s;
    d.reason = why.str();
    return d;
  }
  if (-age > settings_.max_future_s) {
    why << "pose stamped " << -age << " s in the future";
    d.reason = why.str();
    return d;
  }
  if (pose.status == planar_pose::TrackingStatus::lost) {
    d.reason = "tracking lost" + (pose.reason.empty() ? std::string() : ": " + pose.reason);
    return d;
  }
  if (pose.status == planar_pose::TrackingStatus::degraded && !settings_.allow_degraded) {
    d.reason = "tracking degraded" + (pose.reason.empty() ? std::string() : ": " + pose.reason);
    return d;
  }
  const Eigen::Matrix4d m = pose.T_world_projector.matrix();
  const Eigen::Matrix3d r = pose.T_world_projector.linear();
  if (!m.allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::abs(r.determinant() - 1.0) > 1e-6) {
    d.reason = "invalid projector pose (non-finite or not a rotation)";
    return d;
  }
  if (!(content_min_depth_m >= settings_.min_content_depth_m) || !(content_max_depth_m <= settings_.max_content_depth_m)) {
    why << "content depth [" << content_min_depth_m << ", " << content_max_depth_m << "] m outside ["
        << settings_.min_content_depth_m << ", " << settings_.max_content_depth_m << "] m";
    d.reason = why.str();
    return d;
  }
  d.show_content = true;
  return d;
}

void FailSafePolicy::render_fallback(cv::Mat& frame, cv::Size size, const std::string& reason) const {
  frame.create(size, CV_8UC3);
  frame.setTo(cv::Scalar::all(0));
  if (!marker_) return;
  const cv::Scalar red(0, 0, 255);
  const int border = std::max(4, size.height / 60);
  cv::rectangle(frame, cv::Rect(border / 2, border / 2, size.width - border, size.height - border), red, border);
  const std::string title = "TRACKING LOST";
  const double scale = size.height / 270.0;
  const int thickness = std::max(2, size.height / 120);
  int baseline = 0;
  const cv::Size text = cv::getTextSize(title, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  cv::putText(frame, title, cv::Point((size.width - text.width) / 2, (size.height + text.height) / 2),
              cv::FONT_HERSHEY_SIMPLEX, scale, red, thickness, cv::LINE_AA);
  if (!reason.empty()) {
    const double small = scale / 3.0;
    const cv::Size line = cv::getTextSize(reason, cv::FONT_HERSHEY_SIMPLEX, small, 1, &baseline);
    cv::putText(frame, reason, cv::Point(std::max(border * 2, (size.width - line.width) / 2), (size.height + text.height) / 2 + 2 * line.height + text.height / 2),
                cv::FONT_HERSHEY_SIMPLEX, small, red, std::max(1, thickness / 2), cv::LINE_AA);
  }
}

}  // namespace mpar::projection_planar
