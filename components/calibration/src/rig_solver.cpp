// SPDX-License-Identifier: Apache-2.0
#include "mpar/calibration/rig_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace mpar::calibration {

const params::Table<RigSolverSettings>& rig_solver_parameters() {
  using S = RigSolverSettings;
  static const params::Table<S> table = {
      params::field("max_iterations", &S::max_iterations, "",
                    "Levenberg-Marquardt iterations of the joint refinement and of each initial calibration")
          .range(1, 10000),
      params::field("convergence_tolerance", &S::convergence_tolerance, "",
                    "relative drop of the squared residual sum below which an accepted step ends the refinement")
          .above(0.0)
          .at_most(0.01),
      params::field("estimate_k1_k2", &S::estimate_k1_k2, "", "estimate radial k1, k2 (camera and projector); off: 0"),
      params::field("estimate_tangential", &S::estimate_tangential, "",
                    "estimate tangential p1, p2 (camera and projector); off: 0"),
      params::field("estimate_k3", &S::estimate_k3, "", "estimate radial k3 (camera and projector); off: 0"),
      params::field("min_views", &S::min_views, "",
                    "views with min_points_per_view points in both devices needed; fewer: insufficient_data")
          .range(3, 100000),
      params::field("min_points_per_view", &S::min_points_per_view, "",
                    "board points a view needs in the camera and in the projector to be used")
          .range(6, 1000000),
      params::field("joint_refinement", &S::joint_refinement, "",
                    "refine both devices, the board poses and T_camera_projector together; off: per-device "
                    "calibrations and the averaged rig transform"),
      params::field("max_relative_focal_sigma", &S::max_relative_focal_sigma, "",
                    "focal-length 1-sigma / focal length above which the views are degenerate")
          .above(0.0)
          .at_most(1.0),
  };
  return table;
}

void RigSolverSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(rig_solver_parameters(), *this);
  params::throw_if_any(source.empty() ? "rig solver settings" : source, errors);
}

namespace {

// Parameter layout of the joint problem: camera intrinsics, projector intrinsics (each fx fy cx cy
// k1 k2 p1 p2 k3), T_camera_projector (rotation vector, translation), then each used view's
// T_camera_board (rotation vector, translation).
constexpr int kIntrinsics = 9;
constexpr int kCamera = 0;
constexpr int kProjector = kIntrinsics;
constexpr int kRig = 2 * kIntrinsics;
constexpr int kFixedParams = kRig + 6;
// A Jacobi-scaled normal matrix this close to singular leaves a direction unconstrained.
constexpr double kMinConditioning = 1e-14;

struct Observation {
  int view = 0;  // index among the used views
  Eigen::Vector3d board_m;
  Eigen::Vector2d px;
};

struct Problem {
  std::vector<Observation> camera;
  std::vector<Observation> projector;
  int views = 0;
  // 1 / per-axis noise of each device, from its initial calibration's RMS: the camera and the
  // projector measure with different noise (the projector's comes from decoding), and weighting
  // each by its own makes the joint solve the maximum-likelihood one.
  double camera_weight = 1.0;
  double projector_weight = 1.0;
};

Eigen::Matrix3d rotation_of(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

Eigen::Vector3d rotation_vector_of(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Eigen::Isometry3d pose_of(const double* p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_of(Eigen::Vector3d(p[0], p[1], p[2]));
  T.translation() = Eigen::Vector3d(p[3], p[4], p[5]);
  return T;
}

void store_pose(const Eigen::Isometry3d& T, double* p) {
  const Eigen::Vector3d r = rotation_vector_of(T.linear());
  const Eigen::Vector3d t = T.translation();
  for (int i = 0; i < 3; ++i) {
    p[i] = r[i];
    p[3 + i] = t[i];
  }
}

// OpenCV's plumb_bob projection of a point in the device's optical frame.
Eigen::Vector2d project(const double* k, const Eigen::Vector3d& X) {
  const double x = X.x() / X.z();
  const double y = X.y() / X.z();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k[4] * r2 + k[5] * r2 * r2 + k[8] * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * k[6] * x * y + k[7] * (r2 + 2.0 * x * x);
  const double yd = y * radial + k[6] * (r2 + 2.0 * y * y) + 2.0 * k[7] * x * y;
  return {k[0] * xd + k[2], k[1] * yd + k[3]};
}

Eigen::VectorXd residuals(const Problem& problem, const Eigen::VectorXd& x) {
  const int m = 2 * static_cast<int>(problem.camera.size() + problem.projector.size());
  Eigen::VectorXd r(m);
  std::vector<Eigen::Isometry3d> boards(static_cast<std::size_t>(problem.views));
  for (int v = 0; v < problem.views; ++v)
    boards[static_cast<std::size_t>(v)] = pose_of(x.data() + kFixedParams + 6 * v);
  const Eigen::Isometry3d T_projector_camera = pose_of(x.data() + kRig).inverse();
  int i = 0;
  for (const auto& o : problem.camera) {
    const Eigen::Vector2d p = project(x.data() + kCamera, boards[static_cast<std::size_t>(o.view)] * o.board_m);
    r.segment<2>(i) = problem.camera_weight * (p - o.px);
    i += 2;
  }
  for (const auto& o : problem.projector) {
    const Eigen::Vector2d p =
        project(x.data() + kProjector, T_projector_camera * (boards[static_cast<std::size_t>(o.view)] * o.board_m));
    r.segment<2>(i) = problem.projector_weight * (p - o.px);
    i += 2;
  }
  return r;
}

// Central differences over the free parameters; the problem is small (tens of parameters, a few
// thousand residuals), so a dense numeric Jacobian costs milliseconds.
Eigen::MatrixXd jacobian(const Problem& problem, const Eigen::VectorXd& x, const std::vector<int>& free) {
  Eigen::MatrixXd J(2 * static_cast<int>(problem.camera.size() + problem.projector.size()),
                    static_cast<int>(free.size()));
  Eigen::VectorXd xp = x;
  for (std::size_t c = 0; c < free.size(); ++c) {
    const int j = free[c];
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    xp[j] = x[j] + h;
    const Eigen::VectorXd plus = residuals(problem, xp);
    xp[j] = x[j] - h;
    const Eigen::VectorXd minus = residuals(problem, xp);
    xp[j] = x[j];
    J.col(static_cast<Eigen::Index>(c)) = (plus - minus) / (2.0 * h);
  }
  return J;
}

void store_intrinsics(const cv::Mat& K, const cv::Mat& D, double* k) {
  k[0] = K.at<double>(0, 0);
  k[1] = K.at<double>(1, 1);
  k[2] = K.at<double>(0, 2);
  k[3] = K.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) k[4 + i] = i < static_cast<int>(D.total()) ? D.at<double>(i) : 0.0;
}

DeviceIntrinsics intrinsics_of(const double* k, int width_px, int height_px) {
  DeviceIntrinsics d;
  d.width_px = width_px;
  d.height_px = height_px;
  d.K << k[0], 0.0, k[2], 0.0, k[1], k[3], 0.0, 0.0, 1.0;
  for (int i = 0; i < 5; ++i) d.D[static_cast<std::size_t>(i)] = k[4 + i];
  return d;
}

DeviceIntrinsicsSigma sigma_of(const Eigen::VectorXd& s, int offset) {
  DeviceIntrinsicsSigma d;
  d.fx_px = s[offset];
  d.fy_px = s[offset + 1];
  d.cx_px = s[offset + 2];
  d.cy_px = s[offset + 3];
  for (int i = 0; i < 5; ++i) d.D[static_cast<std::size_t>(i)] = s[offset + 4 + i];
  return d;
}

struct Initial {
  Outcome outcome;
  double rms_px = 0.0;  // of the 2-D reprojection errors
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
};

// One device's calibration from its own observations (the projector as an inverse camera).
Initial calibrate_device(const std::vector<std::vector<cv::Point3f>>& object,
                         const std::vector<std::vector<cv::Point2f>>& image, cv::Size size,
                         const RigSolverSettings& settings, const char* device) {
  Initial out;
  int flags = 0;
  if (!settings.estimate_k1_k2) flags |= cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2;
  if (!settings.estimate_tangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (!settings.estimate_k3) flags |= cv::CALIB_FIX_K3;
  out.D = cv::Mat::zeros(1, 5, CV_64F);
  try {
    out.rms_px = cv::calibrateCamera(object, image, size, out.K, out.D, out.rvecs, out.tvecs, flags,
                                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                                      settings.max_iterations, std::numeric_limits<double>::epsilon()));
  } catch (const cv::Exception& e) {
    // The inputs were checked (counts, planarity, finiteness), so what is left is views that
    // do not determine the intrinsics.
    out.outcome = Outcome::failure(Code::degenerate, std::string("the ") + device +
                                                         " calibration could not be initialised (OpenCV: " + e.what() +
                                                         "): the views do not constrain its intrinsics");
    return out;
  }
  if (!cv::checkRange(out.K) || !cv::checkRange(out.D) || !(out.K.at<double>(0, 0) > 0.0) ||
      !(out.K.at<double>(1, 1) > 0.0)) {
    out.outcome = Outcome::failure(Code::degenerate, std::string("the ") + device +
                                                         " calibration gave no finite positive focal length: the "
                                                         "views do not constrain its intrinsics (vary tilt and "
                                                         "distance)");
  }
  return out;
}

Eigen::Isometry3d pose_from_cv(const cv::Mat& rvec, const cv::Mat& tvec) {
  const double p[6] = {rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2),
                       tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)};
  return pose_of(p);
}

}  // namespace

RigCalibration solve_rig_calibration(const RigSolverInput& input, const RigSolverSettings& settings) {
  settings.validate();
  RigCalibration result;
  result.views.resize(input.views.size());
  if (input.camera_width_px <= 0 || input.camera_height_px <= 0 || input.projector_width_px <= 0 ||
      input.projector_height_px <= 0) {
    result.outcome = Outcome::failure(Code::invalid_input, "camera and projector image sizes must be positive");
    return result;
  }

  // Per view: count the observations and check them.
  std::vector<int> used_views;
  for (std::size_t v = 0; v < input.views.size(); ++v) {
    ViewResult& vr = result.views[v];
    for (const auto& p : input.views[v].points) {
      if (!p.board_m.allFinite() || (p.camera_px && !p.camera_px->allFinite()) ||
          (p.projector_px && !p.projector_px->allFinite())) {
        result.outcome = Outcome::failure(Code::invalid_input, "view " + std::to_string(v) + ", point " +
                                                                   std::to_string(p.id) + ": non-finite value");
        return result;
      }
      // cv::calibrateCamera's initialisation (Zhang) needs the board in its z = 0 plane.
      if (std::abs(p.board_m.z()) > 1e-9) {
        result.outcome =
            Outcome::failure(Code::invalid_input, "view " + std::to_string(v) + ", point " + std::to_string(p.id) +
                                                      ": the board must be planar with z = 0");
        return result;
      }
      if (p.camera_px) ++vr.camera_points;
      if (p.projector_px) ++vr.projector_points;
    }
    vr.used = vr.camera_points >= settings.min_points_per_view && vr.projector_points >= settings.min_points_per_view;
    if (vr.used) used_views.push_back(static_cast<int>(v));
  }
  if (static_cast<int>(used_views.size()) < settings.min_views) {
    result.outcome = Outcome::failure(
        Code::insufficient_data,
        std::to_string(used_views.size()) + " of " + std::to_string(input.views.size()) + " views have at least " +
            std::to_string(settings.min_points_per_view) + " board points in both camera and projector; " +
            std::to_string(settings.min_views) +
            " such views are needed (min_views, min_points_per_view): capture more views of varied tilt and "
            "distance");
    return result;
  }

  // The joint problem's observations, and each device's for its initial calibration.
  Problem problem;
  problem.views = static_cast<int>(used_views.size());
  std::vector<std::vector<cv::Point3f>> cam_object, proj_object;
  std::vector<std::vector<cv::Point2f>> cam_image, proj_image;
  for (int u = 0; u < problem.views; ++u) {
    const auto& view = input.views[static_cast<std::size_t>(used_views[static_cast<std::size_t>(u)])];
    cam_object.emplace_back();
    cam_image.emplace_back();
    proj_object.emplace_back();
    proj_image.emplace_back();
    for (const auto& p : view.points) {
      const cv::Point3f b(static_cast<float>(p.board_m.x()), static_cast<float>(p.board_m.y()), 0.0f);
      if (p.camera_px) {
        problem.camera.push_back({u, p.board_m, *p.camera_px});
        cam_object.back().push_back(b);
        cam_image.back().emplace_back(static_cast<float>(p.camera_px->x()), static_cast<float>(p.camera_px->y()));
      }
      if (p.projector_px) {
        problem.projector.push_back({u, p.board_m, *p.projector_px});
        proj_object.back().push_back(b);
        proj_image.back().emplace_back(static_cast<float>(p.projector_px->x()),
                                       static_cast<float>(p.projector_px->y()));
      }
    }
  }

  const Initial cam = calibrate_device(cam_object, cam_image, cv::Size(input.camera_width_px, input.camera_height_px),
                                       settings, "camera");
  if (!cam.outcome.ok()) {
    result.outcome = cam.outcome;
    return result;
  }
  const Initial proj = calibrate_device(
      proj_object, proj_image, cv::Size(input.projector_width_px, input.projector_height_px), settings, "projector");
  if (!proj.outcome.ok()) {
    result.outcome = proj.outcome;
    return result;
  }

  // T_camera_projector per view = T_camera_board * T_projector_board^-1, averaged: the rotation as
  // the normalised mean of sign-aligned quaternions (the views agree to a fraction of a degree),
  // the translation as the mean.
  // Per-axis noise = 2-D RMS / sqrt(2); floored so noise-free data does not give infinite weights.
  problem.camera_weight = 1.0 / std::max(cam.rms_px / std::sqrt(2.0), 1e-3);
  problem.projector_weight = 1.0 / std::max(proj.rms_px / std::sqrt(2.0), 1e-3);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kFixedParams + 6 * problem.views);
  store_intrinsics(cam.K, cam.D, x.data() + kCamera);
  store_intrinsics(proj.K, proj.D, x.data() + kProjector);
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  Eigen::Vector3d t_sum = Eigen::Vector3d::Zero();
  for (int u = 0; u < problem.views; ++u) {
    const auto su = static_cast<std::size_t>(u);
    const Eigen::Isometry3d T_camera_board = pose_from_cv(cam.rvecs[su], cam.tvecs[su]);
    const Eigen::Isometry3d T_projector_board = pose_from_cv(proj.rvecs[su], proj.tvecs[su]);
    const Eigen::Isometry3d T = T_camera_board * T_projector_board.inverse();
    Eigen::Vector4d q = Eigen::Quaterniond(T.linear()).coeffs();
    if (u > 0 && q.dot(q_sum) < 0.0) q = -q;
    q_sum += q;
    t_sum += T.translation();
    store_pose(T_camera_board, x.data() + kFixedParams + 6 * u);
  }
  Eigen::Isometry3d T_rig = Eigen::Isometry3d::Identity();
  T_rig.linear() = Eigen::Quaterniond(q_sum.normalized()).toRotationMatrix();
  T_rig.translation() = t_sum / static_cast<double>(problem.views);
  store_pose(T_rig, x.data() + kRig);

  // Free parameters: all but the distortion terms not estimated.
  std::vector<int> free;
  for (int j = 0; j < static_cast<int>(x.size()); ++j) {
    if (j < kRig) {
      const int term = j % kIntrinsics;  // 4, 5: k1 k2; 6, 7: p1 p2; 8: k3
      if ((term == 4 || term == 5) && !settings.estimate_k1_k2) continue;
      if ((term == 6 || term == 7) && !settings.estimate_tangential) continue;
      if (term == 8 && !settings.estimate_k3) continue;
    }
    free.push_back(j);
  }
  const int n = static_cast<int>(free.size());
  const int m = 2 * static_cast<int>(problem.camera.size() + problem.projector.size());
  if (m <= n) {
    result.outcome =
        Outcome::failure(Code::insufficient_data, std::to_string(m) + " residuals for " + std::to_string(n) +
                                                      " parameters: capture more views or points");
    return result;
  }

  Eigen::VectorXd r = residuals(problem, x);
  double cost = r.squaredNorm();
  bool converged = !settings.joint_refinement;
  if (settings.joint_refinement) {
    double lambda = 1e-3;
    for (int it = 0; it < settings.max_iterations && !converged; ++it) {
      result.iterations = it + 1;
      const Eigen::MatrixXd J = jacobian(problem, x, free);
      const Eigen::MatrixXd A = J.transpose() * J;
      const Eigen::VectorXd g = J.transpose() * r;
      bool accepted = false;
      // Marquardt's diagonal scaling: the parameters span pixels, metres, radians and unitless
      // distortion terms, so the damping follows each one's own curvature.
      for (int attempt = 0; attempt < 20 && !accepted; ++attempt) {
        Eigen::MatrixXd Ad = A;
        for (int c = 0; c < n; ++c) Ad(c, c) += lambda * std::max(A(c, c), 1e-12);
        const Eigen::VectorXd step = Ad.ldlt().solve(-g);
        if (!step.allFinite()) {
          lambda *= 10.0;
          continue;
        }
        Eigen::VectorXd candidate = x;
        for (int c = 0; c < n; ++c) candidate[free[static_cast<std::size_t>(c)]] += step[c];
        const Eigen::VectorXd r_new = residuals(problem, candidate);
        const double cost_new = r_new.allFinite() ? r_new.squaredNorm() : std::numeric_limits<double>::infinity();
        if (cost_new < cost) {
          accepted = true;
          converged = (cost - cost_new) <= settings.convergence_tolerance * cost;
          x = candidate;
          r = r_new;
          cost = cost_new;
          lambda = std::max(lambda / 10.0, 1e-12);
        } else {
          lambda *= 10.0;
        }
      }
      // No step lowers the cost even when heavily damped: x is the minimum to numerical precision.
      if (!accepted) converged = true;
    }
  }

  // Uncertainty at the solution: covariance = sigma^2 (J^T J)^-1 with sigma^2 the variance of the
  // weighted residuals (about 1 when the weights match the noise).
  const Eigen::MatrixXd J = jacobian(problem, x, free);
  const Eigen::MatrixXd A = J.transpose() * J;
  Eigen::VectorXd scale(n);
  for (int c = 0; c < n; ++c) scale[c] = A(c, c) > 0.0 ? 1.0 / std::sqrt(A(c, c)) : 0.0;
  const Eigen::MatrixXd As = scale.asDiagonal() * A * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(As);
  const double largest = eig.eigenvalues().maxCoeff();
  const double smallest = eig.eigenvalues().minCoeff();
  result.normal_conditioning = largest > 0.0 ? std::max(smallest, 0.0) / largest : 0.0;
  const double variance = cost / static_cast<double>(m - n);
  Eigen::VectorXd sigma = Eigen::VectorXd::Zero(x.size());
  bool rank_deficient = !(result.normal_conditioning >= kMinConditioning) || (scale.array() == 0.0).any();
  if (!rank_deficient) {
    const Eigen::VectorXd inv_values = eig.eigenvalues().cwiseInverse();
    const Eigen::MatrixXd cov_s = eig.eigenvectors() * inv_values.asDiagonal() * eig.eigenvectors().transpose();
    for (int c = 0; c < n; ++c) {
      sigma[free[static_cast<std::size_t>(c)]] = std::sqrt(variance * cov_s(c, c)) * scale[c];
    }
  }

  // The result.
  result.camera = intrinsics_of(x.data() + kCamera, input.camera_width_px, input.camera_height_px);
  result.projector = intrinsics_of(x.data() + kProjector, input.projector_width_px, input.projector_height_px);
  result.T_camera_projector = pose_of(x.data() + kRig);
  result.camera_sigma = sigma_of(sigma, kCamera);
  result.projector_sigma = sigma_of(sigma, kProjector);
  result.rotation_sigma_rad = sigma.segment<3>(kRig);
  result.translation_sigma_m = sigma.segment<3>(kRig + 3);
  std::vector<double> cam_sq(static_cast<std::size_t>(problem.views), 0.0),
      proj_sq(static_cast<std::size_t>(problem.views), 0.0);
  std::size_t i = 0;
  double cam_total = 0.0, proj_total = 0.0;
  for (const auto& o : problem.camera) {
    const double e =
        r.segment<2>(static_cast<Eigen::Index>(i)).squaredNorm() / (problem.camera_weight * problem.camera_weight);
    cam_sq[static_cast<std::size_t>(o.view)] += e;
    cam_total += e;
    i += 2;
  }
  for (const auto& o : problem.projector) {
    const double e = r.segment<2>(static_cast<Eigen::Index>(i)).squaredNorm() /
                     (problem.projector_weight * problem.projector_weight);
    proj_sq[static_cast<std::size_t>(o.view)] += e;
    proj_total += e;
    i += 2;
  }
  for (int u = 0; u < problem.views; ++u) {
    const auto su = static_cast<std::size_t>(u);
    ViewResult& vr = result.views[static_cast<std::size_t>(used_views[su])];
    vr.camera_rms_px = std::sqrt(cam_sq[su] / vr.camera_points);
    vr.projector_rms_px = std::sqrt(proj_sq[su] / vr.projector_points);
    vr.T_camera_board = pose_of(x.data() + kFixedParams + 6 * u);
  }
  result.camera_rms_px = std::sqrt(cam_total / static_cast<double>(problem.camera.size()));
  result.projector_rms_px = std::sqrt(proj_total / static_cast<double>(problem.projector.size()));
  result.rms_px =
      std::sqrt((cam_total + proj_total) / static_cast<double>(problem.camera.size() + problem.projector.size()));

  if (rank_deficient) {
    result.outcome = Outcome::failure(
        Code::degenerate, "the normal matrix is rank-deficient (conditioning " +
                              params::to_string(result.normal_conditioning) +
                              "): the views leave a parameter unconstrained; vary the board tilt (up to +-40 deg) "
                              "and distance between views");
    return result;
  }
  // A focal length the views leave free is why a refinement wanders: say that first. Short of
  // convergence the residual inflates every sigma, so only a far larger one (kUnconstrained x the
  // limit) tells a free focal length from an unfinished refinement.
  constexpr double kUnconstrained = 50.0;
  const double rel[4] = {
      result.camera_sigma.fx_px / result.camera.K(0, 0), result.camera_sigma.fy_px / result.camera.K(1, 1),
      result.projector_sigma.fx_px / result.projector.K(0, 0), result.projector_sigma.fy_px / result.projector.K(1, 1)};
  const double worst = *std::max_element(rel, rel + 4);
  if (!(worst <= settings.max_relative_focal_sigma * (converged ? 1.0 : kUnconstrained))) {
    result.outcome = Outcome::failure(
        Code::degenerate, "a focal length is uncertain to " + std::to_string(100.0 * worst) + " % (1 sigma; limit " +
                              std::to_string(100.0 * settings.max_relative_focal_sigma) +
                              " %, max_relative_focal_sigma): the views do not constrain the intrinsics; vary the "
                              "board tilt (up to +-40 deg) and distance between views");
    return result;
  }
  if (!converged) {
    result.outcome = Outcome::failure(Code::not_converged, "the joint refinement did not converge in " +
                                                               std::to_string(settings.max_iterations) +
                                                               " iterations (max_iterations)");
    return result;
  }
  return result;
}

}  // namespace mpar::calibration
