// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_planar/fail_safe.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace mpar::projection_planar {

const params::Table<FailSafeSettings>& fail_safe_parameters() {
  using S = FailSafeSettings;
  static const params::Table<S> table = {
      params::field("max_pose_age_s", &S::max_pose_age_s, "s",
                    "poses older than this are stale: the frame goes dark (the watchdog darkens it without new poses)")
          .above(0.0)
          .at_most(10.0)
          .live(),
      params::field("max_future_s", &S::max_future_s, "s",
                    "poses stamped further ahead of now are rejected (clock error)")
          .range(0.0, 10.0)
          .live(),
      params::field("allow_degraded", &S::allow_degraded, "", "show content while tracking is degraded").live(),
      params::field("min_content_depth_m", &S::min_content_depth_m, "m",
                    "content nearer to the projector than this is implausible: dark")
          .above(0.0)
          .at_most(100.0)
          .live(),
      params::field("max_content_depth_m", &S::max_content_depth_m, "m",
                    "content farther than this is implausible: dark (> min_content_depth_m)")
          .above(0.0)
          .at_most(100.0)
          .live(),
      params::field("fallback", &S::fallback, "",
                    "frame without content: black, or black with a red TRACKING LOST marker")
          .one_of({"dark", "marker"})
          .live(),
  };
  return table;
}

std::vector<std::string> FailSafeSettings::violations(const std::string& prefix) const {
  std::vector<std::string> errors = params::violations(fail_safe_parameters(), *this, prefix);
  if (std::isfinite(max_content_depth_m) && std::isfinite(min_content_depth_m) &&
      !(max_content_depth_m > min_content_depth_m)) {
    errors.push_back(prefix + "max_content_depth_m = " + params::to_string(max_content_depth_m) +
                     ": must be > min_content_depth_m (" + params::to_string(min_content_depth_m) + ")");
  }
  return errors;
}

void FailSafeSettings::validate(const std::string& source) const { params::throw_if_any(source, violations()); }

FailSafePolicy::FailSafePolicy(FailSafeSettings settings) : settings_(std::move(settings)) {
  settings_.validate();
  marker_ = settings_.fallback == "marker";
}

FailSafeDecision FailSafePolicy::decide(const PoseInput& pose, double now_s, double content_min_depth_m,
                                        double content_max_depth_m) const {
  FailSafeDecision d;
  std::ostringstream why;
  why.precision(3);
  auto withhold = [&](Code code, const std::string& detail) {
    d.outcome = Outcome::failure(code, detail);
    return d;
  };
  if (!pose.valid) return withhold(Code::not_initialised, "no pose received");
  const double age = now_s - pose.stamp_s;
  if (!std::isfinite(age)) return withhold(Code::invalid_input, "non-finite pose stamp");
  if (age > settings_.max_pose_age_s) {
    why << "pose stale: " << age << " s > max_pose_age_s " << settings_.max_pose_age_s;
    return withhold(Code::stale, why.str());
  }
  if (-age > settings_.max_future_s) {
    why << "pose stamped " << -age << " s in the future";
    return withhold(Code::stale, why.str());
  }
  const std::string& note = pose.outcome.detail;
  if (!pose.outcome.usable()) {
    return withhold(pose.outcome.code, "tracking lost" + (note.empty() ? std::string() : ": " + note));
  }
  const bool degraded = !pose.outcome.ok();
  if (degraded && !settings_.allow_degraded) {
    return withhold(Code::quality_gate, "tracking degraded" + (note.empty() ? std::string() : ": " + note));
  }
  const Eigen::Matrix4d m = pose.T_world_projector.matrix();
  const Eigen::Matrix3d r = pose.T_world_projector.linear();
  if (!m.allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      std::abs(r.determinant() - 1.0) > 1e-6) {
    return withhold(Code::invalid_input, "invalid projector pose (non-finite or not a rotation)");
  }
  if (!(content_min_depth_m >= settings_.min_content_depth_m) ||
      !(content_max_depth_m <= settings_.max_content_depth_m)) {
    why << "content depth [" << content_min_depth_m << ", " << content_max_depth_m << "] m outside ["
        << settings_.min_content_depth_m << ", " << settings_.max_content_depth_m << "] m";
    return withhold(Code::quality_gate, why.str());
  }
  d.outcome = degraded
                  ? Outcome::failure(Code::degraded, "tracking degraded" + (note.empty() ? std::string() : ": " + note))
                  : Outcome::success();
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
    cv::putText(frame, reason,
                cv::Point(std::max(border * 2, (size.width - line.width) / 2),
                          (size.height + text.height) / 2 + 2 * line.height + text.height / 2),
                cv::FONT_HERSHEY_SIMPLEX, small, red, std::max(1, thickness / 2), cv::LINE_AA);
  }
}

}  // namespace mpar::projection_planar
