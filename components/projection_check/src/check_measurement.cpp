// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/check_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include <mpar/projection_check/projected_tag.hpp>

namespace mpar::projection_check {
namespace {

// Where the camera should see a planned surface point (distorted px), for the search windows.
Eigen::Vector2d predict_camera_px(const planar_pose::CameraInfo& camera, const Eigen::Isometry3d& T_camera_world,
                                  const Eigen::Isometry3d& T_world_surface, const Eigen::Vector2d& planned_m) {
  const Eigen::Vector3d p = T_camera_world * (T_world_surface * Eigen::Vector3d(planned_m.x(), planned_m.y(), 0.0));
  if (!(p.z() > 1e-6)) return {std::nan(""), std::nan("")};
  const Eigen::Vector3d uv = camera.K * (p / p.z());
  return distort_pixels(camera, {uv.head<2>()}).front();
}

// The surface a homography or ray cast maps to has its marks in the drawing's order; the
// mapping functions take parallel vectors of planned points and detections.
void apply_errors(std::vector<MarkRecord>& marks, const std::vector<std::size_t>& at,
                  const std::vector<MarkError>& errors) {
  for (std::size_t k = 0; k < at.size(); ++k) {
    MarkRecord& m = marks[at[k]];
    const MarkError& e = errors[k];
    m.outcome = e.outcome;
    if (!e.outcome.usable()) continue;
    m.measured_m = e.measured_m;
    m.error_x_mm = e.error_x_mm;
    m.error_y_mm = e.error_y_mm;
    m.error_mm = e.error_mm;
  }
}

}  // namespace

CheckDrawing draw_check(const std::vector<CheckSurface>& surfaces, const PinholePx& K_projector,
                        const Eigen::Isometry3d& T_world_projector, cv::Size projector_size,
                        const std::vector<Occluder>& occluders) {
  if (projector_size.width <= 0 || projector_size.height <= 0)
    throw std::invalid_argument("draw_check: the projector size must be positive");
  CheckDrawing d;
  d.K_projector = K_projector;
  d.T_world_projector = T_world_projector;
  d.image = cv::Mat::zeros(projector_size, CV_8UC1);
  const Eigen::Vector3d projector_centre = T_world_projector.translation();
  for (const CheckSurface& s : surfaces) {
    const SurfaceView view = view_of_surface(T_world_projector, s.T_world_surface);
    const double nan = std::nan("");
    auto record = [&](MarkKind kind, int index, const Eigen::Vector2d& planned) {
      MarkRecord m;
      m.surface = s.name;
      m.mapping = s.mapping;
      m.kind = kind;
      m.mark = index;
      m.planned_m = planned;
      m.distance_m = view.outcome.usable() ? view.distance_m : nan;
      m.angle_deg = view.outcome.usable() ? view.angle_deg : nan;
      return m;
    };
    const MarkLayout layout(s.dots);
    const Eigen::Vector3d normal = s.T_world_surface.linear().col(2);
    const bool faces = normal.dot(projector_centre - s.T_world_surface.translation()) > 0.0;
    const Eigen::Matrix3d H = projector_from_surface(K_projector, T_world_projector, s.T_world_surface);
    const std::size_t first = d.marks.size();
    for (const PlannedMark& p : layout.marks()) d.marks.push_back(record(MarkKind::dot, p.index, p.surface_m));
    std::vector<Eigen::Vector2d> tag_planned;
    if (s.has_tag && s.tag.enabled) {
      const auto corners = planned_tag_corners(s.tag);
      tag_planned.assign(corners.begin(), corners.end());
      for (std::size_t k = 0; k < tag_planned.size(); ++k)
        d.marks.push_back(record(MarkKind::tag_corner, static_cast<int>(k), tag_planned[k]));
    }
    if (!faces) {
      for (std::size_t k = first; k < d.marks.size(); ++k)
        d.marks[k].outcome = Outcome::failure(Code::insufficient_data,
                                              "surface '" + s.name + "' faces away from the projector: not drawn");
      continue;
    }
    MarkImage dots;
    try {
      dots = render_marks(layout, H, projector_size);
    } catch (const std::invalid_argument& e) {
      for (std::size_t k = first; k < d.marks.size(); ++k)
        d.marks[k].outcome = Outcome::failure(Code::invalid_input, std::string("not drawn: ") + e.what());
      continue;
    }
    const Eigen::Isometry3d T_projector_world = T_world_projector.inverse();
    for (std::size_t k = 0; k < dots.marks.size(); ++k) {
      MarkRecord& m = d.marks[first + k];
      m.outcome = dots.marks[k].outcome;
      m.drawn = dots.marks[k].outcome.usable();
      m.projector_px = dots.marks[k].projector_px;
      if (!m.drawn || occluders.empty()) continue;
      const Eigen::Vector3d X = s.T_world_surface * Eigen::Vector3d(m.planned_m.x(), m.planned_m.y(), 0.0);
      const auto by = blocked_by(occluders, projector_centre, X);
      if (!by) continue;
      // Erased from this surface's image: its light would land on the mesh in the way.
      const double depth_m = (T_projector_world * X).z();
      const double r_px = 1.5 * 1e-3 * s.dots.mark_radius_mm * std::max(K_projector.fx_px, K_projector.fy_px) /
                              std::max(depth_m, 1e-3) +
                          2.0;
      cv::circle(dots.image,
                 cv::Point(static_cast<int>(std::lround(m.projector_px.x())),
                           static_cast<int>(std::lround(m.projector_px.y()))),
                 static_cast<int>(std::ceil(r_px)), cv::Scalar(0), cv::FILLED);
      m.drawn = false;
      m.outcome =
          Outcome::failure(Code::insufficient_data, "the projector cannot reach it: '" + *by + "' is in the way");
    }
    cv::max(d.image, dots.image, d.image);
    if (s.has_tag && s.tag.enabled) {
      const ProjectedTagImage tag = render_projected_tag(s.tag, H, d.image);
      for (std::size_t k = 0; k < 4; ++k) {
        MarkRecord& m = d.marks[first + dots.marks.size() + k];
        m.outcome = tag.outcome;
        m.drawn = tag.outcome.usable();
        m.projector_px = tag.projector_px[k];
      }
    }
  }
  return d;
}

CheckRecord measure_check(const std::vector<CheckSurface>& surfaces, const planar_pose::TagMap& tag_map,
                          const CheckDrawing& drawing, const CheckObservation& seen, const MeasureSettings& settings,
                          const TagDetectors& tag_detectors, const std::vector<Occluder>& occluders) {
  CheckRecord r;
  r.marks = drawing.marks;
  // The difference image only cancels the wall if the camera stood still between the two frames.
  const Eigen::Isometry3d motion = seen.T_world_camera_reference.inverse() * seen.T_world_camera;
  const double moved_mm = 1000.0 * motion.translation().norm();
  const double turned_deg = Eigen::AngleAxisd(motion.linear()).angle() * 180.0 / M_PI;
  Outcome gate;
  if (!motion.matrix().allFinite()) {
    gate = Outcome::failure(Code::invalid_input, "the tracked camera pose is not finite");
  } else if (moved_mm > settings.max_motion_mm || turned_deg > settings.max_motion_deg) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the rig moved %.2f mm / %.3f deg between the reference and the marks frame (max %.2f mm / %.3f deg)",
                  moved_mm, turned_deg, settings.max_motion_mm, settings.max_motion_deg);
    gate = Outcome::failure(Code::quality_gate, buf);
  }
  const Eigen::Isometry3d T_camera_world = seen.T_world_camera.inverse();
  std::optional<SurfaceHomography> homography;
  std::size_t at = 0;
  for (const CheckSurface& s : surfaces) {
    // This surface's records: its dots, then its tag corners (draw_check's order).
    std::vector<std::size_t> dot_at, tag_at;
    for (; at < r.marks.size() && r.marks[at].surface == s.name; ++at)
      (r.marks[at].kind == MarkKind::dot ? dot_at : tag_at).push_back(at);
    auto measure = [&](const std::vector<std::size_t>& idx, std::vector<DetectedMark> detected) {
      std::vector<Eigen::Vector2d> planned;
      for (std::size_t k = 0; k < idx.size(); ++k) {
        planned.push_back(r.marks[idx[k]].planned_m);
        const MarkRecord& m = r.marks[idx[k]];
        if (!m.drawn) detected[k].outcome = m.outcome;  // never drawn: its reason, not "not found"
        if (!gate.ok()) detected[k].outcome = gate;
        if (m.drawn && detected[k].outcome.usable() && !occluders.empty()) {
          const Eigen::Vector3d X = s.T_world_surface * Eigen::Vector3d(m.planned_m.x(), m.planned_m.y(), 0.0);
          if (const auto by = blocked_by(occluders, seen.T_world_camera.translation(), X))
            detected[k].outcome = Outcome::failure(Code::insufficient_data, "hidden from the camera by '" + *by + "'");
        }
      }
      if (s.mapping == SurfaceMapping::homography) {
        if (!homography)
          homography = estimate_surface_homography(seen.detections, tag_map, seen.camera, settings.mapping);
        apply_errors(r.marks, idx, mark_errors(planned, detected, *homography, seen.camera));
      } else {
        apply_errors(r.marks, idx,
                     mark_errors_ray_cast(planned, detected, seen.camera, seen.T_world_camera, s.T_world_surface));
      }
    };
    std::vector<Eigen::Vector2d> predicted;
    for (std::size_t i : dot_at)
      predicted.push_back(predict_camera_px(seen.camera, T_camera_world, s.T_world_surface, r.marks[i].planned_m));
    if (!dot_at.empty()) measure(dot_at, detect_marks(seen.marks, seen.reference, predicted, settings.detection));
    if (!tag_at.empty()) {
      std::vector<Eigen::Vector2d> corners;
      for (std::size_t i : tag_at)
        corners.push_back(predict_camera_px(seen.camera, T_camera_world, s.T_world_surface, r.marks[i].planned_m));
      std::vector<DetectedMark> found;
      const auto own = tag_detectors.find(s.name);
      if (own != tag_detectors.end() && own->second) {
        found = own->second->detect(seen.marks, seen.reference, corners).corners;
      } else {
        found = detect_projected_tag(seen.marks, seen.reference, s.tag, corners, settings.tag_detector);
      }
      measure(tag_at, found);
    }
    if (seen.truth) {
      for (std::size_t k = 0; k < r.marks.size(); ++k) {
        MarkRecord& m = r.marks[k];
        if (m.surface != s.name || !m.drawn) continue;
        const auto landed = landed_on_surface(seen.truth->K_projector, seen.truth->T_world_projector, m.projector_px,
                                              s.T_world_surface);
        if (landed) m.truth_error_mm = 1000.0 * (*landed - m.planned_m);
      }
    }
  }
  int measured = 0;
  for (const MarkRecord& m : r.marks) measured += m.outcome.usable() ? 1 : 0;
  r.outcome = measured > 0 ? Outcome{} : Outcome::failure(Code::insufficient_data, "no mark was measured");
  if (measured == 0 && !gate.ok()) r.outcome = gate;
  return r;
}

}  // namespace mpar::projection_check
