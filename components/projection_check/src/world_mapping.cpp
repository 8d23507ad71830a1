// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_check/world_mapping.hpp"

#include "mpar/projection_check/surface_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <mpar/planar_pose/homography.hpp>

namespace mpar::projection_check {

const params::Table<WorldMappingSettings>& world_mapping_parameters() {
  using S = WorldMappingSettings;
  static const params::Table<S> table = {
      params::field("min_corners", &S::min_corners, "",
                    "fewest tag corners for H_w^c: 4 fit exactly with no check, 8 (two tags) can be judged")
          .range(4, 10000),
      params::field("max_corner_rms_px", &S::max_corner_rms_px, "px",
                    "largest corner residual RMS through the fitted homography (ideal camera px)")
          .above(0.0),
      params::field("min_spread_ratio", &S::min_spread_ratio, "",
                    "smallest/largest singular value of the corners' spread: refuses corners on a line")
          .above(0.0)
          .at_most(1.0),
  };
  return table;
}

void WorldMappingSettings::validate(const std::string& source) const {
  params::throw_if_any(source.empty() ? "world mapping settings" : source,
                       params::violations(world_mapping_parameters(), *this));
}

Eigen::Vector2d camera_to_surface(const Eigen::Matrix3d& H_surface_camera, const Eigen::Vector2d& ideal_px) {
  const Eigen::Vector3d q = H_surface_camera * ideal_px.homogeneous();
  if (std::abs(q.z()) < 1e-15 * q.head<2>().norm()) {
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  return q.hnormalized();
}

SurfaceHomography estimate_surface_homography(const std::vector<apriltag::Detection>& detections,
                                              const planar_pose::TagMap& tag_map, const planar_pose::CameraInfo& camera,
                                              const WorldMappingSettings& settings) {
  settings.validate();
  SurfaceHomography out;
  try {
    camera.validate();
  } catch (const std::invalid_argument& e) {
    out.outcome = Outcome::failure(Code::invalid_input, e.what());
    return out;
  }
  std::vector<Eigen::Vector2d> pixels, board;
  std::vector<int> seen;
  for (const auto& d : detections) {
    const int index = tag_map.index_of(d.id);
    if (index < 0 || std::find(seen.begin(), seen.end(), d.id) != seen.end()) continue;
    seen.push_back(d.id);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d px(d.corners_px[k].x, d.corners_px[k].y);
      if (!px.allFinite()) {
        out.outcome = Outcome::failure(Code::invalid_input, "tag " + std::to_string(d.id) + ": a corner is not finite");
        return out;
      }
      pixels.push_back(px);
      board.push_back(tag_map.corners_board_m[static_cast<std::size_t>(index)][static_cast<std::size_t>(k)]);
    }
  }
  out.corners_used = static_cast<int>(pixels.size());
  if (out.corners_used < settings.min_corners) {
    out.outcome = Outcome::failure(Code::insufficient_data, std::to_string(out.corners_used) +
                                                                " corners of mapped tags, H_w^c needs " +
                                                                std::to_string(settings.min_corners));
    return out;
  }
  const std::vector<Eigen::Vector2d> ideal = planar_pose::undistort_pixels(camera, pixels);
  // Corners along one line determine nothing across it.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : ideal) mean += p;
  mean /= static_cast<double>(ideal.size());
  Eigen::MatrixXd centred(ideal.size(), 2);
  for (std::size_t i = 0; i < ideal.size(); ++i)
    centred.row(static_cast<Eigen::Index>(i)) = (ideal[i] - mean).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> spread(centred);
  const double ratio = spread.singularValues()(0) > 0 ? spread.singularValues()(1) / spread.singularValues()(0) : 0.0;
  if (ratio < settings.min_spread_ratio) {
    out.outcome = Outcome::failure(Code::degenerate,
                                   "the tag corners lie on a line (spread ratio " + std::to_string(ratio) + ")");
    return out;
  }
  const auto H_camera_surface = planar_pose::estimate_homography_dlt(board, ideal);
  if (!H_camera_surface || std::abs(H_camera_surface->determinant()) < 1e-300) {
    out.outcome = Outcome::failure(Code::degenerate, "the DLT found no homography for the tag corners");
    return out;
  }
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < ideal.size(); ++i) {
    sum_sq += ((*H_camera_surface * board[i].homogeneous()).hnormalized() - ideal[i]).squaredNorm();
  }
  out.corner_rms_px = std::sqrt(sum_sq / static_cast<double>(ideal.size()));
  out.H_surface_camera = H_camera_surface->inverse();
  out.H_surface_camera /= out.H_surface_camera(2, 2);
  if (out.corner_rms_px > settings.max_corner_rms_px) {
    out.outcome = Outcome::failure(Code::quality_gate, "tag corner RMS " + std::to_string(out.corner_rms_px) +
                                                           " px through H_w^c is above " +
                                                           std::to_string(settings.max_corner_rms_px));
  }
  return out;
}

std::vector<MarkError> mark_errors(const MarkLayout& layout, const std::vector<DetectedMark>& detected,
                                   const SurfaceHomography& homography, const planar_pose::CameraInfo& camera) {
  // The layout's index is its position, so the generic form over planned points is this one.
  std::vector<Eigen::Vector2d> planned;
  for (const PlannedMark& m : layout.marks()) planned.push_back(m.surface_m);
  return mark_errors(planned, detected, homography, camera);
}

ErrorSummary summarise(const std::vector<MarkError>& errors) {
  ErrorSummary s;
  s.planned = static_cast<int>(errors.size());
  std::vector<double> norms;
  double sum_sq = 0.0;
  for (const auto& e : errors) {
    if (!e.outcome.usable()) continue;
    norms.push_back(e.error_mm);
    sum_sq += e.error_mm * e.error_mm;
    s.mean_x_mm += e.error_x_mm;
    s.mean_y_mm += e.error_y_mm;
    s.max_mm = std::max(s.max_mm, e.error_mm);
  }
  s.usable = static_cast<int>(norms.size());
  if (norms.empty()) {
    s.outcome = Outcome::failure(Code::insufficient_data, "no usable mark among " + std::to_string(s.planned));
    return s;
  }
  std::sort(norms.begin(), norms.end());
  const std::size_t n = norms.size();
  s.median_mm = n % 2 ? norms[n / 2] : 0.5 * (norms[n / 2 - 1] + norms[n / 2]);
  s.rms_mm = std::sqrt(sum_sq / static_cast<double>(n));
  s.mean_x_mm /= static_cast<double>(n);
  s.mean_y_mm /= static_cast<double>(n);
  return s;
}

}  // namespace mpar::projection_check
