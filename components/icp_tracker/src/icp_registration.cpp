// SPDX-License-Identifier: Apache-2.0
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mpar/icp_tracker/icp_registration.hpp>
#include <sstream>
#include <stdexcept>

#include "neighbour_index.hpp"
#include "spatial_order.hpp"

namespace mpar::icp {
namespace {

using Clock = std::chrono::steady_clock;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

constexpr double kPi = 3.14159265358979323846;
double deg(double rad) { return rad * 180.0 / kPi; }
double rad(double deg) { return deg * kPi / 180.0; }

/// Normal equations of one correspondence pass, parametrised as x = (L·ω, t): a rotation ω about
/// world axes through the transformed source centroid c, scaled by the cloud radius L so the
/// rotational and translational blocks are comparable (meaningful eigenvalue ratios).
struct Linearisation {
  Matrix6d H = Matrix6d::Zero();  // weighted Σ JᵀJ
  Vector6d g = Vector6d::Zero();  // weighted Σ Jᵀr
  Matrix6d H_unweighted = Matrix6d::Zero();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double radius_m = 1.0;
  int inliers = 0;
  double sum_sq_inliers = 0.0;
};

Linearisation linearise(const std::vector<Eigen::Vector3f>& source_world, const std::vector<std::uint32_t>& nn,
                        const std::vector<Eigen::Vector3f>& target_points,
                        const std::vector<Eigen::Vector3f>& target_normals, double huber_delta_m) {
  Linearisation lin;
  for (const auto& q : source_world) lin.centroid += q.cast<double>();
  lin.centroid /= static_cast<double>(source_world.size());
  double sum_r2 = 0.0;
  for (const auto& q : source_world) sum_r2 += (q.cast<double>() - lin.centroid).squaredNorm();
  lin.radius_m = std::max(1e-3, std::sqrt(sum_r2 / static_cast<double>(source_world.size())));
  const double inv_l = 1.0 / lin.radius_m;

  // Accumulate in float-free double; 21 unique entries of H suffice, mirrored at the end.
  for (std::size_t i = 0; i < source_world.size(); ++i) {
    if (nn[i] == kNoNeighbour) continue;
    const Eigen::Vector3d q = source_world[i].cast<double>();
    const Eigen::Vector3d t = target_points[nn[i]].cast<double>();
    const Eigen::Vector3d n = target_normals[nn[i]].cast<double>();
    const double r = n.dot(q - t);
    Vector6d J;
    J.head<3>() = (q - lin.centroid).cross(n) * inv_l;
    J.tail<3>() = n;
    const double a = std::abs(r);
    const double w = a <= huber_delta_m ? 1.0 : huber_delta_m / a;
    lin.H.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
    lin.H_unweighted.selfadjointView<Eigen::Upper>().rankUpdate(J, 1.0);
    lin.g += w * r * J;
    ++lin.inliers;
    lin.sum_sq_inliers += r * r;
  }
  lin.H = lin.H.selfadjointView<Eigen::Upper>();
  lin.H_unweighted = lin.H_unweighted.selfadjointView<Eigen::Upper>();
  return lin;
}

/// Applies x = (L·ω, t) about the centroid c: q' = R(ω)(q − c) + c + t, composed in `world`.
Eigen::Isometry3d apply_update(const Eigen::Isometry3d& T, const Vector6d& x, const Linearisation& lin) {
  const Eigen::Vector3d w = x.head<3>() / lin.radius_m;
  const double angle = w.norm();
  const Eigen::Matrix3d R =
      angle > 0.0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.linear() = R;
  delta.translation() = lin.centroid + x.tail<3>() - R * lin.centroid;
  Eigen::Isometry3d out = delta * T;
  // Re-orthonormalise: many float-precision updates must not accumulate shear.
  const Eigen::Quaterniond qn(out.linear());
  out.linear() = qn.normalized().toRotationMatrix();
  return out;
}

void transform_into(const std::vector<Eigen::Vector3f>& src, const Eigen::Isometry3d& T,
                    std::vector<Eigen::Vector3f>& out) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  out.resize(src.size());
  for (std::size_t i = 0; i < src.size(); ++i) out[i] = R * src[i] + t;
}

/// The gates a registration failed: the outcome's code is the first failed gate's in the order
/// insufficient_data, diverged, degenerate, quality_gate (the most basic cause first); the detail
/// lists every failed gate.
struct FailedGates {
  std::string detail;
  Code code = Code::ok;
  int rank = 0;

  void add(Code c, const std::string& text) {
    if (!detail.empty()) detail += "; ";
    detail += text;
    const int r = c == Code::insufficient_data ? 4 : c == Code::diverged ? 3 : c == Code::degenerate ? 2 : 1;
    if (r > rank) {
      rank = r;
      code = c;
    }
  }
  Outcome outcome() const { return detail.empty() ? Outcome::success() : Outcome::failure(code, detail); }
};

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace

double rotation_angle_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Matrix3d R = a.linear().transpose() * b.linear();
  const double c = std::clamp((R.trace() - 1.0) * 0.5, -1.0, 1.0);
  return deg(std::acos(c));
}

double translation_distance_m(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

IcpRegistration::IcpRegistration(const RegistrationSettings& settings) : settings_(settings) {
  params::throw_if_any("IcpRegistration", settings_.violations(""));
}

IcpRegistration::~IcpRegistration() = default;
IcpRegistration::IcpRegistration(IcpRegistration&&) noexcept = default;
IcpRegistration& IcpRegistration::operator=(IcpRegistration&&) noexcept = default;

void IcpRegistration::set_target(const std::vector<Eigen::Vector3f>& points_world,
                                 const std::vector<Eigen::Vector3f>& normals_world) {
  std::vector<std::string> problems;
  if (points_world.empty()) problems.push_back("target points are empty");
  if (points_world.size() != normals_world.size())
    problems.push_back("target has " + std::to_string(points_world.size()) + " points but " +
                       std::to_string(normals_world.size()) + " normals");
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    if (!points_world[i].allFinite()) {
      problems.push_back("target point " + std::to_string(i) + " is not finite");
      break;
    }
  }
  for (std::size_t i = 0; i < normals_world.size(); ++i) {
    if (!normals_world[i].allFinite() || std::abs(normals_world[i].norm() - 1.0F) > 1e-3F) {
      problems.push_back("target normal " + std::to_string(i) + " is not a finite unit vector");
      break;
    }
  }
  if (!problems.empty()) {
    std::string msg = "IcpRegistration::set_target:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }
  const std::vector<std::uint32_t> kept = thin_target(points_world, settings_.target_voxel_leaf_m);
  std::vector<Eigen::Vector3f> kept_points(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) kept_points[i] = points_world[kept[i]];
  const std::vector<std::uint32_t> order = spatial_order(kept_points);
  target_points_.resize(order.size());
  target_normals_.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    target_points_[i] = kept_points[order[i]];
    target_normals_[i] = normals_world[kept[order[i]]];
  }
  index_.reset();
  pcl_index_.reset();
  gicp_.reset();
  // Build what the configured method needs now (once); the others on first use.
  neighbour_index(settings_.neighbour_search);
  if (settings_.method == IcpMethod::gicp) gicp_backend();
}

bool IcpRegistration::has_target() const { return !target_points_.empty(); }
std::size_t IcpRegistration::target_size() const { return target_points_.size(); }

const NeighbourIndex& IcpRegistration::neighbour_index(NeighbourSearch which) const {
  if (which == NeighbourSearch::pcl_kdtree_flann) {
    if (!pcl_index_) pcl_index_ = make_pcl_flann_index(target_points_);
    return *pcl_index_;
  }
  if (!index_) index_ = make_nanoflann_index(target_points_);
  return *index_;
}

GicpBackend& IcpRegistration::gicp_backend() const {
  if (!gicp_) gicp_ = make_gicp_backend(target_points_);
  return *gicp_;
}

IcpResult IcpRegistration::align(const std::vector<Eigen::Vector3f>& points_depth,
                                 const Eigen::Isometry3d& T_world_depth_guess) const {
  return align(points_depth, T_world_depth_guess, settings_);
}

IcpResult IcpRegistration::align(const std::vector<Eigen::Vector3f>& points_depth,
                                 const Eigen::Isometry3d& T_world_depth_guess, const RegistrationSettings& s) const {
  const auto t0 = Clock::now();
  IcpResult res;
  res.T_world_depth = T_world_depth_guess;
  const auto finish = [&](IcpResult& r) -> IcpResult {
    r.timings.total_ms = ms_since(t0);
    return r;
  };
  try {
    if (const auto v = s.violations(""); !v.empty()) {
      std::string detail = "invalid settings:";
      for (const auto& line : v) detail += " " + line + ";";
      res.outcome = Outcome::failure(Code::invalid_input, detail);
      return finish(res);
    }
    if (!has_target()) {
      res.outcome = Outcome::failure(Code::not_initialised, "no target (set_target not called)");
      return finish(res);
    }
    if (!T_world_depth_guess.matrix().allFinite()) {
      res.outcome = Outcome::failure(Code::invalid_input, "guess T_world_depth is not finite");
      return finish(res);
    }
    if (points_depth.empty()) {
      res.outcome = Outcome::failure(Code::invalid_input, "empty cloud");
      return finish(res);
    }

    const std::vector<Eigen::Vector3f> source =
        prepare_source(points_depth, s.voxel_leaf_m, s.max_stage_points(), s.min_range_m, s.seed, s.max_input_points);
    res.timings.prepare_ms = ms_since(t0);
    if (source.size() < static_cast<std::size_t>(s.min_source_points)) {
      res.source_points_used = static_cast<int>(source.size());
      res.outcome = Outcome::failure(Code::insufficient_data, "too few valid points: " + std::to_string(source.size()) +
                                                                  " < " + std::to_string(s.min_source_points));
      return finish(res);
    }

    const auto t_solve = Clock::now();
    const NeighbourIndex& index = neighbour_index(s.neighbour_search);
    std::vector<Eigen::Vector3f> stage_source, source_world;
    std::vector<std::uint32_t> nn;
    std::vector<float> d2;
    Eigen::Isometry3d T = T_world_depth_guess;
    Linearisation lin;
    const double conv_t = s.convergence_translation_m;
    const double conv_r = rad(s.convergence_rotation_deg);
    const auto stage_points = [&](const IcpStage& st) {
      const std::size_t n =
          st.source_points == 0 ? source.size() : std::min(source.size(), static_cast<std::size_t>(st.source_points));
      std::vector<Eigen::Vector3f> out;
      out.reserve(n);
      for (const std::uint32_t i :
           spatial_order(std::vector<Eigen::Vector3f>(source.begin(), source.begin() + static_cast<std::ptrdiff_t>(n))))
        out.push_back(source[i]);
      return out;
    };

    if (s.method == IcpMethod::gicp) {
      res.converged = true;
      for (const IcpStage& st : s.stages) {
        stage_source = stage_points(st);
        const GicpOutcome g = gicp_backend().align(stage_source, T, st, s);
        T = g.T_world_depth;
        res.iterations += g.iterations;
        if (st.max_iterations > 1) res.converged = res.converged && g.converged;
      }
      // Quality with the same point-to-plane measure as the other method.
      const double d = s.stages.back().max_correspondence_distance_m;
      transform_into(stage_source, T, source_world);
      index.nearest(source_world, static_cast<float>(d * d), nn, d2);
      lin = linearise(source_world, nn, target_points_, target_normals_, s.huber_delta_m);
    } else {
      res.converged = true;
      for (const IcpStage& st : s.stages) {
        stage_source = stage_points(st);
        const float max_d2 = static_cast<float>(st.max_correspondence_distance_m * st.max_correspondence_distance_m);
        bool stage_converged = false;
        for (int it = 0; it < st.max_iterations; ++it) {
          transform_into(stage_source, T, source_world);
          index.nearest(source_world, max_d2, nn, d2, it > 0);
          // Quality figures come from this last linearisation: at most one (sub-threshold, or
          // refinement) update before the returned pose.
          lin = linearise(source_world, nn, target_points_, target_normals_, s.huber_delta_m);
          if (lin.inliers < 6) break;
          // Tiny Levenberg damping keeps a (detected, reported) degenerate system solvable.
          const Matrix6d A = lin.H + 1e-9 * (lin.H.trace() + 1.0) * Matrix6d::Identity();
          const Vector6d x = A.ldlt().solve(-lin.g);
          if (!x.allFinite()) break;
          T = apply_update(T, x, lin);
          ++res.iterations;
          if (x.tail<3>().norm() < conv_t && x.head<3>().norm() / lin.radius_m < conv_r) {
            stage_converged = true;
            break;
          }
        }
        if (st.max_iterations > 1) res.converged = res.converged && stage_converged;
        if (lin.inliers < 6) break;
      }
    }
    res.source_points_used = static_cast<int>(stage_source.size());
    const double fine_d = s.stages.back().max_correspondence_distance_m;
    res.timings.solve_ms = ms_since(t_solve);

    res.T_world_depth = T;
    res.inlier_ratio = static_cast<double>(lin.inliers) / static_cast<double>(stage_source.size());
    res.rmse_m = lin.inliers > 0 ? std::sqrt(lin.sum_sq_inliers / lin.inliers) : 0.0;
    res.step_translation_m = translation_distance_m(T_world_depth_guess, T);
    res.step_rotation_deg = rotation_angle_deg(T_world_depth_guess, T);
    if (lin.inliers >= 6) {
      const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(lin.H_unweighted);
      const double lmax = eig.eigenvalues()(5);
      res.eigenvalue_ratio = lmax > 0.0 ? std::max(0.0, eig.eigenvalues()(0)) / lmax : 0.0;
      res.weakest_direction = eig.eigenvectors().col(0);
      res.degenerate = res.eigenvalue_ratio < s.min_eigenvalue_ratio;
      if (!res.degenerate) {
        Eigen::Matrix<double, 6, 1> d;
        d << 1.0 / lin.radius_m, 1.0 / lin.radius_m, 1.0 / lin.radius_m, 1.0, 1.0, 1.0;
        // x = D⁻¹(ω, t) with D = diag(1/L, 1): Cov(ω, t) = D Cov(x) D.
        const Matrix6d cov_x = res.rmse_m * res.rmse_m * lin.H_unweighted.inverse();
        res.covariance = d.asDiagonal() * cov_x * d.asDiagonal();
      }
    }

    FailedGates failed;
    if (lin.inliers < 6) failed.add(Code::insufficient_data, "no correspondences within " + fmt(fine_d) + " m");
    if (res.inlier_ratio < s.min_inlier_ratio)
      failed.add(Code::quality_gate, "inlier ratio " + fmt(res.inlier_ratio) + " < " + fmt(s.min_inlier_ratio));
    if (lin.inliers >= 6 && res.rmse_m > s.max_rmse_m)
      failed.add(Code::quality_gate, "rmse " + fmt(res.rmse_m) + " m > " + fmt(s.max_rmse_m) + " m");
    if (res.degenerate)
      failed.add(Code::degenerate, "degenerate geometry: eigenvalue ratio " + fmt(res.eigenvalue_ratio) + " < " +
                                       fmt(s.min_eigenvalue_ratio));
    if (res.step_translation_m > s.max_step_translation_m)
      failed.add(Code::diverged, "diverged: moved " + fmt(res.step_translation_m) + " m from the guess (max " +
                                     fmt(s.max_step_translation_m) + " m)");
    if (res.step_rotation_deg > s.max_step_rotation_deg)
      failed.add(Code::diverged, "diverged: turned " + fmt(res.step_rotation_deg) + " deg from the guess (max " +
                                     fmt(s.max_step_rotation_deg) + " deg)");
    res.outcome = failed.outcome();
  } catch (const std::exception& e) {
    res.outcome = Outcome::failure(Code::internal_error, e.what());
  }
  return finish(res);
}

}  // namespace mpar::icp
