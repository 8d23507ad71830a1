// SPDX-License-Identifier: Apache-2.0
#include <chrono>
#include <cmath>
#include <mpar/icp_tracker/icp_tracker.hpp>
#include <stdexcept>

namespace mpar::icp {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

const IcpSettings& validated(const IcpSettings& s) {
  s.validate("IcpTracker");
  return s;
}

/// T scaled along its geodesic: the same screw motion for `factor` times as long.
Eigen::Isometry3d scaled_motion(const Eigen::Isometry3d& delta, double factor) {
  const Eigen::AngleAxisd aa(delta.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(aa.angle() * factor, aa.axis()).toRotationMatrix();
  out.translation() = delta.translation() * factor;
  return out;
}

}  // namespace

const char* to_string(TrackState state) {
  switch (state) {
    case TrackState::uninitialised: return "uninitialised";
    case TrackState::tracking: return "tracking";
    case TrackState::lost: return "lost";
  }
  return "unknown";
}

IcpTracker::IcpTracker(const IcpSettings& settings)
    : settings_(validated(settings)), registration_(settings.tracking) {}

void IcpTracker::update_live_settings(const IcpSettings& settings) {
  settings.validate("IcpTracker settings");
  std::string fixed;
  for (const auto& f : icp_parameters()) {
    if (f.change == params::Change::live) continue;
    if (f.get(settings) != f.get(settings_)) fixed += (fixed.empty() ? "" : ", ") + f.name;
  }
  if (!fixed.empty()) throw std::invalid_argument("IcpTracker: " + fixed + " can only be set at construction");
  // Every registration setting is passed to align() per update; the target (built with the
  // construction's settings) is untouched.
  settings_ = settings;
}

void IcpTracker::set_target(const std::vector<Eigen::Vector3f>& points_world,
                            const std::vector<Eigen::Vector3f>& normals_world) {
  registration_.set_target(points_world, normals_world);
  reset();
}

void IcpTracker::reset() {
  state_ = TrackState::uninitialised;
  has_pose_ = false;
  has_previous_ = false;
}

std::optional<Eigen::Isometry3d> IcpTracker::last_pose() const {
  if (!has_pose_) return std::nullopt;
  return T_world_depth_;
}

void IcpTracker::accept(double stamp_s, const Eigen::Isometry3d& T_world_depth) {
  if (has_pose_) {
    previous_T_world_depth_ = T_world_depth_;
    previous_stamp_s_ = stamp_s_;
    has_previous_ = true;
  }
  T_world_depth_ = T_world_depth;
  stamp_s_ = stamp_s;
  has_pose_ = true;
}

Eigen::Isometry3d IcpTracker::predict(double stamp_s) const {
  if (!settings_.constant_velocity_prediction || !has_previous_) return T_world_depth_;
  const double dt_last = stamp_s_ - previous_stamp_s_;
  const double dt = stamp_s - stamp_s_;
  if (!(dt_last > 0.0) || !(dt > 0.0) || dt > settings_.max_prediction_gap_s ||
      dt_last > settings_.max_prediction_gap_s)
    return T_world_depth_;
  // The last world-frame motion, repeated for the new interval.
  const Eigen::Isometry3d delta = T_world_depth_ * previous_T_world_depth_.inverse();
  return scaled_motion(delta, dt / dt_last) * T_world_depth_;
}

TrackResult IcpTracker::initialise(double stamp_s, const std::vector<Eigen::Vector3f>& points_depth,
                                   const Eigen::Isometry3d& T_world_depth_tag) {
  TrackResult r;
  r.action = TrackAction::initialised;
  r.T_world_depth_guess = T_world_depth_tag;
  r.icp = registration_.align(points_depth, T_world_depth_tag, settings_.initialisation);
  r.T_world_depth = r.icp.T_world_depth;
  if (r.icp.outcome.ok()) {
    has_pose_ = false;  // no velocity across a re-initialisation
    has_previous_ = false;
    accept(stamp_s, r.icp.T_world_depth);
    state_ = TrackState::tracking;
    r.outcome = Outcome::success();
  } else {
    if (state_ == TrackState::tracking) state_ = TrackState::lost;
    r.outcome = Outcome::failure(r.icp.outcome.code, "initialisation from tag pose failed: " + r.icp.outcome.detail);
  }
  r.state = state_;
  return r;
}

TrackResult IcpTracker::update(double stamp_s, const std::vector<Eigen::Vector3f>& points_depth,
                               const std::optional<Eigen::Isometry3d>& T_world_depth_from_tags) {
  const auto t0 = std::chrono::steady_clock::now();
  TrackResult r;
  const bool tag_ok = T_world_depth_from_tags && T_world_depth_from_tags->matrix().allFinite();

  if (!std::isfinite(stamp_s)) {
    r.outcome = Outcome::failure(Code::invalid_input, "stamp is not finite");
  } else if (state_ != TrackState::tracking) {
    if (tag_ok) {
      r = initialise(stamp_s, points_depth, *T_world_depth_from_tags);
    } else if (T_world_depth_from_tags) {
      r.outcome =
          Outcome::failure(Code::invalid_input, std::string(to_string(state_)) +
                                                    ": waiting for a tag pose (the given tag pose is not finite)");
    } else {
      r.outcome = Outcome::failure(Code::not_initialised, std::string(to_string(state_)) + ": waiting for a tag pose");
    }
  } else {
    r.action = TrackAction::tracked;
    r.T_world_depth_guess = predict(stamp_s);
    r.icp = registration_.align(points_depth, r.T_world_depth_guess, settings_.tracking);
    r.T_world_depth = r.icp.T_world_depth;
    if (r.icp.outcome.ok()) {
      accept(stamp_s, r.icp.T_world_depth);
      r.outcome = Outcome::success();
    } else {
      state_ = TrackState::lost;
      has_pose_ = false;
      has_previous_ = false;
      r.outcome = Outcome::failure(r.icp.outcome.code, "tracking lost: " + r.icp.outcome.detail);
      if (settings_.reinitialise_in_same_frame && tag_ok) {
        const std::string lost_detail = r.outcome.detail;
        r = initialise(stamp_s, points_depth, *T_world_depth_from_tags);
        // The code is the re-initialisation's (the last attempt); the detail tells both.
        if (!r.outcome.ok()) r.outcome.detail = lost_detail + "; " + r.outcome.detail;
      }
    }
  }
  r.state = state_;
  r.time_ms = ms_since(t0);
  return r;
}

}  // namespace mpar::icp
