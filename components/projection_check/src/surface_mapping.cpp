// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/surface_mapping.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <opencv2/core.hpp>

namespace mpar::projection_check {

namespace {

// A ray counts as parallel to a plane when the cosine between it and the normal is below this.
// Only truly grazing rays are refused: a steep but finite incidence still gives an honest (large)
// error rather than none.
constexpr double kParallelCos = 1e-9;
// A centre closer to the plane than this (metres) is in it: the plane is seen edge-on.
constexpr double kInPlane_m = 1e-9;

bool rigid(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 && R.determinant() > 0.0;
}

/// Where a ray (origin, direction, both in the surface frame) meets z = 0.
enum class Hit { in_front, parallel, behind };
Hit intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, Eigen::Vector2d& at) {
  if (std::abs(direction.z()) <= kParallelCos * direction.norm()) return Hit::parallel;
  const double t = -origin.z() / direction.z();
  if (!(t > 0.0)) return Hit::behind;
  at = (origin + t * direction).head<2>();
  return Hit::in_front;
}

}  // namespace

Eigen::Matrix3d PinholePx::matrix() const {
  Eigen::Matrix3d K;
  K << fx_px, 0.0, cx_px, 0.0, fy_px, cy_px, 0.0, 0.0, 1.0;
  return K;
}

PinholePx pinhole_of(const planar_pose::CameraInfo& info) {
  return PinholePx{info.K(0, 0), info.K(1, 1), info.K(0, 2), info.K(1, 2)};
}

Eigen::Matrix3d projector_from_surface(const PinholePx& K_projector, const Eigen::Isometry3d& T_world_projector,
                                       const Eigen::Isometry3d& T_world_surface) {
  const Eigen::Isometry3d T_projector_surface = T_world_projector.inverse() * T_world_surface;
  Eigen::Matrix3d M;
  M.col(0) = T_projector_surface.linear().col(0);
  M.col(1) = T_projector_surface.linear().col(1);
  M.col(2) = T_projector_surface.translation();
  return K_projector.matrix() * M;
}

std::vector<MarkError> mark_errors(const std::vector<Eigen::Vector2d>& planned_surface_m,
                                   const std::vector<DetectedMark>& detected, const SurfaceHomography& homography,
                                   const planar_pose::CameraInfo& camera) {
  if (detected.size() != planned_surface_m.size()) {
    throw std::invalid_argument("mark_errors: " + std::to_string(detected.size()) + " detections for " +
                                std::to_string(planned_surface_m.size()) + " planned marks");
  }
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(detected.size());
  for (const auto& d : detected) pixels.push_back(d.outcome.usable() ? d.camera_px : Eigen::Vector2d::Zero());
  const std::vector<Eigen::Vector2d> ideal =
      homography.outcome.usable() ? planar_pose::undistort_pixels(camera, pixels) : pixels;
  std::vector<MarkError> out;
  out.reserve(detected.size());
  for (std::size_t i = 0; i < detected.size(); ++i) {
    MarkError e;
    e.index = static_cast<int>(i);
    e.planned_m = planned_surface_m[i];
    if (!detected[i].outcome.usable()) {
      e.outcome = detected[i].outcome;
    } else if (!homography.outcome.usable()) {
      e.outcome = Outcome::failure(Code::not_initialised, "no usable H_w^c: " + homography.outcome.to_string());
    } else {
      e.measured_m = camera_to_surface(homography.H_surface_camera, ideal[i]);
      if (!e.measured_m.allFinite()) {
        e.outcome = Outcome::failure(Code::invalid_input, "mark " + std::to_string(e.index) + " maps to infinity");
      } else {
        e.outcome = detected[i].outcome;
        e.error_x_mm = 1000.0 * (e.measured_m.x() - e.planned_m.x());
        e.error_y_mm = 1000.0 * (e.measured_m.y() - e.planned_m.y());
        e.error_mm = std::hypot(e.error_x_mm, e.error_y_mm);
      }
    }
    out.push_back(e);
  }
  return out;
}

std::vector<MarkError> mark_errors_ray_cast(const std::vector<Eigen::Vector2d>& planned_surface_m,
                                            const std::vector<DetectedMark>& detected,
                                            const planar_pose::CameraInfo& camera,
                                            const Eigen::Isometry3d& T_world_camera,
                                            const Eigen::Isometry3d& T_world_surface) {
  if (detected.size() != planned_surface_m.size()) {
    throw std::invalid_argument("mark_errors_ray_cast: " + std::to_string(detected.size()) + " detections for " +
                                std::to_string(planned_surface_m.size()) + " planned marks");
  }
  // One rule for the whole frame, checked once.
  Outcome frame_rule;
  if (!rigid(T_world_camera)) {
    frame_rule = Outcome::failure(Code::invalid_input, "T_world_camera is not a finite rigid transform");
  } else if (!rigid(T_world_surface)) {
    frame_rule = Outcome::failure(Code::invalid_input, "T_world_surface is not a finite rigid transform");
  } else {
    try {
      camera.validate();
    } catch (const std::invalid_argument& e) {
      frame_rule = Outcome::failure(Code::invalid_input, e.what());
    }
  }
  const Eigen::Isometry3d T_surface_camera = T_world_surface.inverse() * T_world_camera;
  const Eigen::Vector3d origin = T_surface_camera.translation();
  if (frame_rule.ok() && !(origin.z() > kInPlane_m)) {
    frame_rule =
        Outcome::failure(Code::insufficient_data, "surface faces away from the camera (camera " +
                                                      std::to_string(origin.z()) + " m along the surface normal)");
  }

  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(detected.size());
  for (const auto& d : detected) {
    pixels.push_back(d.outcome.usable() && d.camera_px.allFinite() ? d.camera_px : Eigen::Vector2d::Zero());
  }
  const std::vector<Eigen::Vector2d> ideal = frame_rule.ok() ? planar_pose::undistort_pixels(camera, pixels) : pixels;
  const Eigen::Matrix3d K_inv = frame_rule.ok() ? Eigen::Matrix3d(camera.K.inverse()) : Eigen::Matrix3d::Identity();

  std::vector<MarkError> out;
  out.reserve(detected.size());
  for (std::size_t i = 0; i < detected.size(); ++i) {
    MarkError e;
    e.index = static_cast<int>(i);
    e.planned_m = planned_surface_m[i];
    const std::string name = "mark " + std::to_string(e.index);
    if (!detected[i].outcome.usable()) {
      e.outcome = detected[i].outcome;
    } else if (!frame_rule.ok()) {
      e.outcome = frame_rule;
    } else if (!detected[i].camera_px.allFinite() || !ideal[i].allFinite()) {
      e.outcome = Outcome::failure(Code::invalid_input, name + ": the detected pixel is not finite");
    } else {
      const Eigen::Vector3d direction = T_surface_camera.linear() * (K_inv * ideal[i].homogeneous());
      switch (intersect(origin, direction, e.measured_m)) {
        case Hit::parallel:
          e.outcome = Outcome::failure(Code::invalid_input, name + ": the camera ray is parallel to the surface plane");
          break;
        case Hit::behind:
          e.outcome = Outcome::failure(Code::insufficient_data,
                                       name + ": the camera ray meets the surface plane behind the camera");
          break;
        case Hit::in_front:
          e.outcome = detected[i].outcome;
          e.error_x_mm = 1000.0 * (e.measured_m.x() - e.planned_m.x());
          e.error_y_mm = 1000.0 * (e.measured_m.y() - e.planned_m.y());
          e.error_mm = std::hypot(e.error_x_mm, e.error_y_mm);
          break;
      }
    }
    if (!e.outcome.usable()) e.measured_m.setZero();
    out.push_back(e);
  }
  return out;
}

std::optional<Eigen::Vector2d> landed_on_surface(const PinholePx& K_projector_true,
                                                 const Eigen::Isometry3d& T_world_projector_true,
                                                 const Eigen::Vector2d& projector_px,
                                                 const Eigen::Isometry3d& T_world_surface) {
  const Eigen::Isometry3d T_surface_projector = T_world_surface.inverse() * T_world_projector_true;
  const Eigen::Vector3d origin = T_surface_projector.translation();
  const Eigen::Vector3d ray((projector_px.x() - K_projector_true.cx_px) / K_projector_true.fx_px,
                            (projector_px.y() - K_projector_true.cy_px) / K_projector_true.fy_px, 1.0);
  const Eigen::Vector3d direction = T_surface_projector.linear() * ray;
  if (!origin.allFinite() || !direction.allFinite() || !(origin.z() > kInPlane_m)) return std::nullopt;
  Eigen::Vector2d at;
  if (intersect(origin, direction, at) != Hit::in_front || !at.allFinite()) return std::nullopt;
  return at;
}

SurfaceView view_of_surface(const Eigen::Isometry3d& T_world_projector, const Eigen::Isometry3d& T_world_surface) {
  SurfaceView view;
  if (!rigid(T_world_projector) || !rigid(T_world_surface)) {
    view.outcome = Outcome::failure(Code::invalid_input, "a pose is not a finite rigid transform");
    return view;
  }
  const Eigen::Isometry3d T_surface_projector = T_world_surface.inverse() * T_world_projector;
  const Eigen::Vector3d origin = T_surface_projector.translation();
  const Eigen::Vector3d axis = T_surface_projector.linear().col(2);
  if (!(origin.z() > kInPlane_m)) {
    view.outcome =
        Outcome::failure(Code::insufficient_data, "surface faces away from the projector (projector " +
                                                      std::to_string(origin.z()) + " m along the surface normal)");
    return view;
  }
  Eigen::Vector2d at;
  if (intersect(origin, axis, at) != Hit::in_front) {
    view.outcome = Outcome::failure(Code::insufficient_data,
                                    "the projector's optical axis does not meet the surface plane in front");
    return view;
  }
  view.distance_m = -origin.z() / axis.z();
  // The reversed axis points from the surface to the projector; its angle to the normal in the
  // surface's x-z plane is the rotation about y.
  view.angle_deg = std::atan2(-axis.x(), -axis.z()) * 180.0 / M_PI;
  return view;
}

MarkImage render_marks_on_surfaces(const std::vector<SurfaceMarks>& surfaces, const PinholePx& K_projector,
                                   const Eigen::Isometry3d& T_world_projector, cv::Size projector_size_px) {
  if (projector_size_px.width <= 0 || projector_size_px.height <= 0) {
    throw std::invalid_argument("render_marks_on_surfaces: empty projector size");
  }
  MarkImage out;
  out.image = cv::Mat::zeros(projector_size_px, CV_8UC1);
  const bool projector_ok = rigid(T_world_projector);
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    const SurfaceMarks& surface = surfaces[s];
    const std::size_t n = surface.layout.marks().size();
    Outcome refused;
    if (!projector_ok || !rigid(surface.T_world_surface)) {
      refused = Outcome::failure(Code::invalid_input,
                                 "surface " + std::to_string(s) + ": a pose is not a finite rigid transform");
    } else {
      const double height_m = (surface.T_world_surface.inverse() * T_world_projector).translation().z();
      if (!(height_m > kInPlane_m)) {
        refused = Outcome::failure(Code::insufficient_data,
                                   "surface " + std::to_string(s) + ": surface faces away from the projector");
      }
    }
    if (!refused.ok()) {
      RenderedMark rm;
      rm.outcome = refused;
      out.marks.insert(out.marks.end(), n, rm);
      continue;
    }
    const Eigen::Matrix3d H = projector_from_surface(K_projector, T_world_projector, surface.T_world_surface);
    // render_marks fixes the homography's free sign by the layout centre; when that centre is behind
    // the projector, the sign it picks would draw the marks behind the projector and refuse those in
    // front, so such a surface is refused whole (reported, never drawn wrongly).
    const MarkSettings& ms = surface.layout.settings();
    const Eigen::Vector2d centre{ms.origin_x_m + 0.5 * ms.width_m, ms.origin_y_m + 0.5 * ms.height_m};
    if (!((H * centre.homogeneous()).z() > 0.0)) {
      RenderedMark rm;
      rm.outcome = Outcome::failure(Code::insufficient_data,
                                    "surface " + std::to_string(s) + ": its marks' centre is behind the projector");
      out.marks.insert(out.marks.end(), n, rm);
      continue;
    }
    const MarkImage one = render_marks(surface.layout, H, projector_size_px);
    cv::max(out.image, one.image, out.image);
    out.marks.insert(out.marks.end(), one.marks.begin(), one.marks.end());
  }
  return out;
}

}  // namespace mpar::projection_check
