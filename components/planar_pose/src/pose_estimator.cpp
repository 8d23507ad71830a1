// SPDX-License-Identifier: Apache-2.0
#include "mpar/planar_pose/pose_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>
#include <opencv2/calib3d.hpp>

#include "mpar/planar_pose/homography.hpp"
#include "refine_lm.hpp"

namespace mpar::planar_pose {
namespace {

struct Correspondences {
  std::vector<Eigen::Vector2d> board_m;  // the paper's X~_w (board plane, Z = 0)
  std::vector<Eigen::Vector3d> world_m;
  std::vector<Eigen::Vector2d> pixels;  // ideal (undistorted) pixels
  std::vector<int> ids;                 // the tag of each corner
  int tags = 0;
  int ignored = 0;
  std::vector<int> border_rejected;
  std::string notes;

  int distinct_tags() const {
    std::vector<int> u = ids;
    std::sort(u.begin(), u.end());
    return static_cast<int>(std::unique(u.begin(), u.end()) - u.begin());
  }
};

void append(std::string& reasons, const std::string& reason) {
  if (reason.empty()) return;
  reasons += (reasons.empty() ? "" : "; ") + reason;
}

std::string id_list(const std::vector<int>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size(); ++i) out += (i ? ", " : "") + std::to_string(ids[i]);
  return out;
}

std::string number(double v) {
  std::ostringstream out;
  out.precision(3);
  out << v;
  return out.str();
}

// A corner within `margin` px of the image border (raw pixels, OpenCV convention: the image
// spans [-0.5, size - 0.5]); libapriltag clamps the corners of a cut tag there.
bool near_border(const Eigen::Vector2d& p, const CameraInfo& camera, double margin) {
  if (margin <= 0.0) return false;
  return p.x() < margin - 0.5 || p.y() < margin - 0.5 || p.x() > camera.width_px - 0.5 - margin ||
         p.y() > camera.height_px - 0.5 - margin;
}

Correspondences gather(const TagMap& map, const CameraInfo& camera, const std::vector<TagObservation>& observations,
                       const PoseSettings& settings) {
  Correspondences out;
  std::map<int, int> seen;
  for (const auto& obs : observations) {
    if (obs.family == map.family && map.index_of(obs.id) >= 0) ++seen[obs.id];
  }
  int unknown = 0, duplicated = 0, bad = 0;
  std::vector<Eigen::Vector2d> raw;
  for (const auto& obs : observations) {
    const int index = obs.family == map.family ? map.index_of(obs.id) : -1;
    if (index < 0) {
      ++unknown;
      continue;
    }
    if (seen[obs.id] > 1) {
      ++duplicated;
      continue;
    }
    bool finite = true, cut = false;
    for (const auto& c : obs.corners_px) {
      finite = finite && c.allFinite();
      cut = cut || near_border(c, camera, settings.border_margin_px);
    }
    if (!finite) {
      ++bad;
      continue;
    }
    if (cut) {
      out.border_rejected.push_back(obs.id);
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      raw.push_back(obs.corners_px[k]);
      out.board_m.push_back(map.corners_board_m[static_cast<std::size_t>(index)][k]);
      out.world_m.push_back(map.tags[static_cast<std::size_t>(index)].corners_world_m[k]);
      out.ids.push_back(obs.id);
    }
    ++out.tags;
  }
  out.ignored = unknown + duplicated + bad;
  std::sort(out.border_rejected.begin(), out.border_rejected.end());
  if (unknown) append(out.notes, std::to_string(unknown) + " tag(s) not in map '" + map.name + "' ignored");
  if (duplicated) append(out.notes, std::to_string(duplicated) + " detections of duplicated ids ignored");
  if (bad) append(out.notes, std::to_string(bad) + " tag(s) with non-finite corners ignored");
  if (!out.border_rejected.empty()) {
    append(out.notes, "tag(s) " + id_list(out.border_rejected) + " rejected: a corner within border_margin_px " +
                          number(settings.border_margin_px) + " of the image border");
  }
  out.pixels = undistort_pixels(camera, raw);
  return out;
}

std::optional<Eigen::Isometry3d> solve_ippe(const Correspondences& c, const Eigen::Matrix3d& k) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (std::size_t i = 0; i < c.board_m.size(); ++i) {
    object.emplace_back(c.board_m[i].x(), c.board_m[i].y(), 0.0);
    image.emplace_back(c.pixels[i].x(), c.pixels[i].y());
  }
  cv::Matx33d kc;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) kc(r, col) = k(r, col);
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, kc, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE)) return std::nullopt;
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  // OpenCV 4.6 IPPE returns NaN for an exactly fronto-parallel view with R = diag(1,-1,-1).
  if (!cv::checkRange(rvec) || !cv::checkRange(tvec)) return std::nullopt;
  cv::Matx33d rot;
  cv::Rodrigues(rvec, rot);
  Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) T_camera_board.linear()(r, col) = rot(r, col);
    T_camera_board.translation()(r) = tvec.at<double>(r);
  }
  return T_camera_board;
}

// The corners in the board frame as 3-D points (z = 0), for the LM.
std::vector<Eigen::Vector3d> board_points(const Correspondences& c) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(c.board_m.size());
  for (const auto& b : c.board_m) out.emplace_back(b.x(), b.y(), 0.0);
  return out;
}

// LM on the reprojection error from two starts (the paper's homography pose and IPPE), keeping
// the lower cost: guards against a bad start and the planar two-fold ambiguity.
std::optional<Eigen::Isometry3d> solve_refined(const Correspondences& c, const Eigen::Matrix3d& k,
                                               const std::optional<Eigen::Isometry3d>& from_homography,
                                               double huber_delta_px) {
  const std::vector<Eigen::Vector3d> object = board_points(c);
  std::optional<detail::LmResult> best;
  for (const auto& start : {from_homography, solve_ippe(c, k)}) {
    if (!start || !start->matrix().allFinite()) continue;
    const detail::LmResult lm = detail::refine_pose_lm(*start, object, c.pixels, k, huber_delta_px);
    if (lm.finite && std::isfinite(lm.cost) && (!best || lm.cost < best->cost)) best = lm;
  }
  if (!best) return std::nullopt;
  return best->T_camera_object;
}

// Drops the corners whose residual at T_camera_board is far above the rest (max(min_px,
// factor x median)) and solves again from that pose, until none is dropped (at most 3 rounds, and
// never below 4 corners). Returns the tags that lost corners.
std::vector<int> reject_outliers(Correspondences& c, const Eigen::Matrix3d& k, Eigen::Isometry3d& T_camera_board,
                                 const PoseSettings& settings, int& corners_rejected, double& threshold_px) {
  std::vector<int> tags;
  if (settings.outlier_factor <= 0.0) return tags;
  for (int round = 0; round < 3; ++round) {
    const std::vector<double> e = detail::residual_lengths_px(T_camera_board, board_points(c), c.pixels, k);
    std::vector<double> sorted = e;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double limit = std::max(settings.outlier_min_px, settings.outlier_factor * sorted[sorted.size() / 2]);
    Correspondences in = c;
    in.board_m.clear();
    in.world_m.clear();
    in.pixels.clear();
    in.ids.clear();
    std::vector<int> dropped;
    for (std::size_t i = 0; i < e.size(); ++i) {
      if (e[i] <= limit) {
        in.board_m.push_back(c.board_m[i]);
        in.world_m.push_back(c.world_m[i]);
        in.pixels.push_back(c.pixels[i]);
        in.ids.push_back(c.ids[i]);
      } else {
        dropped.push_back(c.ids[i]);
      }
    }
    if (dropped.empty() || in.pixels.size() < 4) break;
    const detail::LmResult lm =
        detail::refine_pose_lm(T_camera_board, board_points(in), in.pixels, k, settings.huber_delta_px);
    if (!lm.finite) break;
    corners_rejected += static_cast<int>(dropped.size());
    threshold_px = limit;
    tags.insert(tags.end(), dropped.begin(), dropped.end());
    c = std::move(in);
    T_camera_board = lm.T_camera_object;
  }
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

// Residuals (predicted - observed) in ideal pixels; false if any point is behind the camera.
bool residuals(const Eigen::Isometry3d& T_camera_world, const Eigen::Matrix3d& k, const Correspondences& c,
               Eigen::VectorXd& r) {
  r.resize(static_cast<Eigen::Index>(2 * c.world_m.size()));
  bool in_front = true;
  for (std::size_t i = 0; i < c.world_m.size(); ++i) {
    const Eigen::Vector3d p = T_camera_world * c.world_m[i];
    in_front = in_front && p.z() > 0.0;
    const Eigen::Vector3d q = k * p;
    r(static_cast<Eigen::Index>(2 * i)) = q.x() / q.z() - c.pixels[i].x();
    r(static_cast<Eigen::Index>(2 * i + 1)) = q.y() / q.z() - c.pixels[i].y();
  }
  return in_front;
}

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T_world_camera, const Eigen::Matrix<double, 6, 1>& d) {
  Eigen::Isometry3d out = T_world_camera;
  out.translation() += d.head<3>();
  const double angle = d.tail<3>().norm();
  if (angle > 0.0) out.linear() = Eigen::AngleAxisd(angle, d.tail<3>() / angle).toRotationMatrix() * out.linear();
  return out;
}

Eigen::Matrix<double, 6, 6> covariance(const Eigen::Isometry3d& T_world_camera, const Eigen::Matrix3d& k,
                                       const Correspondences& c, double ssr, double min_sigma_px) {
  const Eigen::Index m = static_cast<Eigen::Index>(2 * c.world_m.size());
  Eigen::Matrix<double, Eigen::Dynamic, 6> j(m, 6);
  constexpr double kStep = 1e-6;
  Eigen::VectorXd plus, minus;
  for (int p = 0; p < 6; ++p) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
    d(p) = kStep;
    residuals(perturbed(T_world_camera, d).inverse(), k, c, plus);
    residuals(perturbed(T_world_camera, -d).inverse(), k, c, minus);
    j.col(p) = (plus - minus) / (2 * kStep);
  }
  const double dof = static_cast<double>(m) - 6.0;
  const double sigma2 = std::max(dof > 0 ? ssr / dof : 0.0, min_sigma_px * min_sigma_px);
  const Eigen::Matrix<double, 6, 6> jtj = j.transpose() * j;
  Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(jtj);
  if (!lu.isInvertible()) {
    return Eigen::Matrix<double, 6, 6>::Constant(std::numeric_limits<double>::infinity());
  }
  return sigma2 * lu.inverse();
}

}  // namespace

PoseResult solve_pose(const TagMap& map, const CameraInfo& camera,
                      const std::optional<Eigen::Isometry3d>& T_camera_projector,
                      const std::vector<TagObservation>& observations, PoseMethod method,
                      const PoseSettings& settings) {
  PoseResult result;
  result.method = method;
  result.T_world_projector.matrix().setConstant(std::numeric_limits<double>::quiet_NaN());
  if (map.corners_board_m.size() != map.tags.size()) {
    result.outcome = Outcome::failure(Code::invalid_input, "tag map not built by make_tag_map/load_tag_map");
    return result;
  }
  Correspondences c = gather(map, camera, observations, settings);
  result.tags_used = c.tags;
  result.corners_used = static_cast<int>(c.pixels.size());
  result.tags_ignored = c.ignored;
  result.border_rejected_ids = c.border_rejected;

  auto lost = [&](Code code, const std::string& why) {
    result.outcome = Outcome::failure(code, why);
    append(result.outcome.detail, c.notes);
    return result;
  };
  if (c.tags == 0) return lost(Code::insufficient_data, "no tags of the map visible");
  if (c.tags < settings.min_tags) {
    return lost(Code::insufficient_data,
                "too few tags: " + std::to_string(c.tags) + " < min_tags " + std::to_string(settings.min_tags));
  }

  std::optional<Eigen::Isometry3d> T_camera_board;
  const auto h = estimate_homography_dlt(c.board_m, c.pixels);
  if (h) T_camera_board = decompose_homography(*h, camera.K, c.board_m.front());
  if (method == PoseMethod::homography) {
    if (!h) return lost(Code::degenerate, "degenerate homography (collinear or non-finite corners)");
  } else {
    T_camera_board = solve_refined(c, camera.K, T_camera_board, settings.huber_delta_px);
    if (T_camera_board && T_camera_board->matrix().allFinite()) {
      double threshold_px = 0.0;
      result.outlier_rejected_ids =
          reject_outliers(c, camera.K, *T_camera_board, settings, result.corners_rejected, threshold_px);
      if (!result.outlier_rejected_ids.empty()) {
        append(c.notes, std::to_string(result.corners_rejected) + " corner(s) of tag(s) " +
                            id_list(result.outlier_rejected_ids) + " rejected: residual > " + number(threshold_px) +
                            " px");
        c.tags = c.distinct_tags();
        result.tags_used = c.tags;
        result.corners_used = static_cast<int>(c.pixels.size());
      }
    }
  }
  if (!T_camera_board || !T_camera_board->matrix().allFinite())
    return lost(Code::not_converged, "pose solver failed (non-finite pose)");

  result.T_world_camera = map.T_world_board * T_camera_board->inverse();
  if (T_camera_projector) {
    result.T_world_projector = result.T_world_camera * *T_camera_projector;
    result.has_projector_pose = true;
  }
  const Eigen::Vector3d camera_in_board = T_camera_board->inverse().translation();
  if (!(camera_in_board.z() > 0.0)) return lost(Code::quality_gate, "camera behind the board");

  Eigen::VectorXd r;
  const bool in_front = residuals(result.T_world_camera.inverse(), camera.K, c, r);
  if (!in_front) return lost(Code::quality_gate, "a tag corner lies behind the camera");
  const double ssr = r.squaredNorm();
  result.rms_px = std::sqrt(ssr / static_cast<double>(c.pixels.size()));
  result.covariance = covariance(result.T_world_camera, camera.K, c, ssr, settings.covariance_min_sigma_px);
  if (!std::isfinite(result.rms_px) || !result.T_world_camera.matrix().allFinite() ||
      (result.has_projector_pose && !result.T_world_projector.matrix().allFinite())) {
    return lost(Code::not_converged, "non-finite pose or residual");
  }
  const std::string rms = number(result.rms_px);
  if (result.rms_px > settings.max_rms_px) {
    return lost(Code::quality_gate, "reprojection RMS " + rms + " px > max_rms_px " + number(settings.max_rms_px));
  }

  std::string soft;
  if (c.tags < settings.min_tags_ok) {
    append(soft, "only " + std::to_string(c.tags) + " tag(s) < min_tags_ok " + std::to_string(settings.min_tags_ok));
  }
  if (result.rms_px > settings.warn_rms_px) append(soft, "reprojection RMS " + rms + " px > warn_rms_px");
  result.outcome = soft.empty() ? Outcome::success() : Outcome::failure(Code::degraded, soft);
  append(result.outcome.detail, c.notes);
  return result;
}

PoseEstimator::PoseEstimator(TagMap map, CameraInfo camera, std::optional<Eigen::Isometry3d> T_camera_projector,
                             PoseSettings settings)
    : map_(std::move(map)), camera_(std::move(camera)), settings_(std::move(settings)), method_(PoseMethod::refined) {
  settings_.validate();
  camera_.validate("planar_pose camera");
  if (T_camera_projector) set_T_camera_projector(*T_camera_projector);
  if (map_.tags.empty() || map_.corners_board_m.size() != map_.tags.size()) {
    throw std::invalid_argument("tag map: empty or not built by make_tag_map/load_tag_map");
  }
  method_ = *parse_pose_method(settings_.method);
}

void PoseEstimator::update_live_settings(const PoseSettings& settings) {
  settings.validate("planar_pose settings");
  if (settings.method != settings_.method) {
    throw std::invalid_argument("planar_pose settings: method can only be set at construction");
  }
  settings_ = settings;
}

void PoseEstimator::set_T_camera_projector(const Eigen::Isometry3d& T_camera_projector) {
  if (!T_camera_projector.matrix().allFinite()) throw std::invalid_argument("T_camera_projector: must be finite");
  T_camera_projector_ = T_camera_projector;
}

PoseResult PoseEstimator::estimate(const std::vector<TagObservation>& observations, double stamp_s) {
  PoseResult result = solve_pose(map_, camera_, T_camera_projector_, observations, method_, settings_);
  if (!result.has_pose()) return result;
  const double dt = stamp_s - previous_stamp_s_;
  if (have_previous_ && dt >= 0.0 && dt <= settings_.jump_window_s) {
    const Eigen::Isometry3d delta = previous_T_world_camera_.inverse() * result.T_world_camera;
    const double moved = delta.translation().norm();
    const double turned = Eigen::AngleAxisd(delta.linear()).angle();
    if (moved > settings_.max_jump_m || turned > settings_.max_jump_rad) {
      std::ostringstream why;
      why.precision(3);
      why << "pose jump " << moved << " m / " << turned << " rad in " << dt << " s";
      const std::string notes = result.outcome.detail;
      result.outcome = Outcome::failure(Code::degraded, why.str() + (notes.empty() ? "" : "; " + notes));
    }
  }
  have_previous_ = true;
  previous_stamp_s_ = stamp_s;
  previous_T_world_camera_ = result.T_world_camera;
  return result;
}

}  // namespace mpar::planar_pose
