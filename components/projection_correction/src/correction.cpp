// SPDX-License-Identifier: Apache-2.0
#include "mpar/projection_correction/correction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace mpar::projection_correction {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

}  // namespace

const params::Table<CorrectionSettings>& correction_parameters() {
  using S = CorrectionSettings;
  static const params::Table<S> table = {
      params::field("estimate_rotation", &S::estimate_rotation, "", "estimate the rotation of T_camera_projector"),
      params::field("estimate_translation", &S::estimate_translation, "",
                    "estimate the translation of T_camera_projector"),
      params::choice("focal", &S::focal,
                     {{"fixed", FocalMode::fixed}, {"common", FocalMode::common}, {"separate", FocalMode::separate}},
                     "projector focal lengths: fixed (held), common (one scale), separate (fx and fy each)"),
      params::field("estimate_principal_point", &S::estimate_principal_point, "",
                    "estimate the projector principal point cx, cy"),
      params::choice("loss", &S::loss, {{"huber", Loss::huber}, {"cauchy", Loss::cauchy}},
                     "robust loss: huber (linear above the scale) or cauchy (far outliers weigh almost nothing)"),
      params::field("loss_scale_mm", &S::loss_scale_mm, "mm",
                    "in-plane distance where the loss stops being quadratic (about 3x the mark noise)")
          .above(0.0)
          .at_most(1000.0),
      params::field("outlier_threshold_mm", &S::outlier_threshold_mm, "mm",
                    "residual after the fit above which a mark is an outlier (left out of RMS, sigma, gates)")
          .above(0.0)
          .at_most(1000.0),
      params::field("max_iterations", &S::max_iterations, "",
                    "Levenberg-Marquardt iterations; reaching it: not_converged")
          .range(1, 10000),
      params::field("convergence_tolerance", &S::convergence_tolerance, "",
                    "relative drop of the robust cost below which an accepted step ends the fit")
          .above(0.0)
          .at_most(0.01),
      params::field("max_translation_mm", &S::max_translation_mm, "mm",
                    "largest move of the projector centre a correction may make; beyond: quality_gate")
          .above(0.0)
          .at_most(1000.0),
      params::field("max_rotation_deg", &S::max_rotation_deg, "deg",
                    "largest turn of the projector a correction may make; beyond: quality_gate")
          .above(0.0)
          .at_most(45.0),
      params::field("max_focal_percent", &S::max_focal_percent, "%",
                    "largest change of a projector focal length a correction may make; beyond: quality_gate")
          .above(0.0)
          .at_most(50.0),
      params::field("max_principal_point_px", &S::max_principal_point_px, "px",
                    "largest move of cx or cy a correction may make; beyond: quality_gate")
          .above(0.0)
          .at_most(1000.0),
      params::field("min_marks", &S::min_marks, "", "usable marks needed; fewer: insufficient_data").range(6, 10000000),
      params::field("min_poses", &S::min_poses, "", "distinct camera poses needed; fewer: insufficient_data")
          .range(1, 100000),
      params::field("min_pose_separation_m", &S::min_pose_separation_m, "m",
                    "camera positions this far apart are distinct poses")
          .above(0.0),
      params::field("min_pose_separation_deg", &S::min_pose_separation_deg, "deg",
                    "camera orientations this far apart are distinct poses")
          .above(0.0)
          .at_most(180.0),
      params::field("min_conditioning", &S::min_conditioning, "",
                    "smallest / largest eigenvalue of the scaled normal matrix below which the layout is degenerate")
          .above(0.0)
          .at_most(1.0),
      params::field("max_sigma_fraction", &S::max_sigma_fraction, "",
                    "1-sigma / bound of a parameter above which it is not constrained: degenerate")
          .above(0.0)
          .at_most(10.0),
      params::field("min_improvement_fraction", &S::min_improvement_fraction, "",
                    "the RMS after must be below (1 - this) x the RMS before, else quality_gate")
          .range(0.0, 0.99),
  };
  return table;
}

void CorrectionSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(correction_parameters(), *this);
  params::throw_if_any(source.empty() ? "projection correction settings" : source, errors);
}

const params::Table<CorrectorSettings>& corrector_parameters() {
  using S = CorrectorSettings;
  static const params::Table<S> table = [] {
    params::Table<S> t = params::nested("estimator", &S::estimator, correction_parameters());
    t.push_back(params::field("max_observations", &S::max_observations, "", "newest observations kept in the window")
                    .range(1, 100000));
    t.push_back(params::field("max_age_s", &S::max_age_s, "s",
                              "observations older than this (camera stamps, to the newest) leave the window")
                    .above(0.0));
    t.push_back(params::field("verify_min_marks", &S::verify_min_marks, "",
                              "marks drawn after a correction needed to judge it (kept or rolled back)")
                    .range(1, 10000000));
    t.push_back(params::field("rollback_margin", &S::rollback_margin, "",
                              "rolled back when the later marks' RMS with the correction exceeds (1 + this) x "
                              "their RMS with the calibration it replaced")
                    .range(0.0, 10.0));
    return t;
  }();
  return table;
}

void CorrectorSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(corrector_parameters(), *this);
  params::throw_if_any(source.empty() ? "projection corrector settings" : source, errors);
}

ProjectorCalibration apply_correction(const ProjectorCalibration& reference, const Correction& c) {
  ProjectorCalibration out = reference;
  out.fx_px = reference.fx_px * (1.0 + c.focal_x_scale);
  out.fy_px = reference.fy_px * (1.0 + c.focal_y_scale);
  out.cx_px = reference.cx_px + c.cx_px;
  out.cy_px = reference.cy_px + c.cy_px;
  const double angle = c.rotation_rad.norm();
  const Eigen::Matrix3d dR =
      angle > 0.0 ? Eigen::AngleAxisd(angle, c.rotation_rad / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  out.T_camera_projector.linear() = dR * reference.T_camera_projector.linear();
  out.T_camera_projector.translation() = reference.T_camera_projector.translation() + c.translation_m;
  return out;
}

namespace {

// One mark prepared for the fit: the pixel it was drawn at, its surface plane and the in-plane axes.
struct PreparedMark {
  int observation = 0;
  int mark = 0;
  Eigen::Vector2d u_px;
  Eigen::Vector3d landed_m;
  Eigen::Vector3d normal;
  double d_m = 0.0;
  Eigen::Vector3d e1, e2;
  Eigen::Isometry3d T_world_camera;
};

bool finite_calibration(const ProjectorCalibration& c) {
  return std::isfinite(c.fx_px) && std::isfinite(c.fy_px) && std::isfinite(c.cx_px) && std::isfinite(c.cy_px) &&
         c.T_camera_projector.matrix().allFinite() && c.fx_px > 0.0 && c.fy_px > 0.0;
}

// Returns the detail of the first invalid value, or empty.
std::string invalid_input(const std::vector<Observation>& observations, const ProjectorCalibration& reference) {
  if (!finite_calibration(reference)) return "the reference calibration has a non-finite or non-positive value";
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const Observation& o = observations[i];
    const std::string where = "observation " + std::to_string(i);
    if (!std::isfinite(o.stamp_s) || !o.T_world_camera.matrix().allFinite()) {
      return where + ": non-finite stamp or camera pose";
    }
    if (!finite_calibration(o.calibration)) return where + ": its calibration has a non-finite or non-positive value";
    if (!o.surface_world.normal.allFinite() || o.surface_world.normal.norm() < 1e-9 ||
        !std::isfinite(o.surface_world.d_m)) {
      return where + ": the surface plane has a zero or non-finite normal";
    }
    for (std::size_t k = 0; k < o.marks.size(); ++k) {
      const Mark& m = o.marks[k];
      if (!m.planned_world_m.allFinite() || !m.landed_world_m.allFinite() ||
          (m.surface_normal_world && (!m.surface_normal_world->allFinite() || m.surface_normal_world->norm() < 1e-9))) {
        return where + ", mark " + std::to_string(k) + ": a non-finite point or a zero normal";
      }
    }
  }
  return "";
}

// The projector pixel the mark was drawn at, or empty when the planned point is behind the projector.
std::optional<Eigen::Vector2d> drawn_pixel(const Observation& o, const Mark& m) {
  const Eigen::Isometry3d T_projector_world = (o.T_world_camera * o.calibration.T_camera_projector).inverse();
  const Eigen::Vector3d p = T_projector_world * m.planned_world_m;
  if (p.z() < 1e-6) return std::nullopt;
  return Eigen::Vector2d(o.calibration.fx_px * p.x() / p.z() + o.calibration.cx_px,
                         o.calibration.fy_px * p.y() / p.z() + o.calibration.cy_px);
}

std::vector<PreparedMark> prepare(const std::vector<Observation>& observations) {
  std::vector<PreparedMark> out;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const Observation& o = observations[i];
    for (std::size_t k = 0; k < o.marks.size(); ++k) {
      const Mark& m = o.marks[k];
      const auto u = drawn_pixel(o, m);
      if (!u) continue;
      PreparedMark p;
      p.observation = static_cast<int>(i);
      p.mark = static_cast<int>(k);
      p.u_px = *u;
      p.landed_m = m.landed_world_m;
      p.T_world_camera = o.T_world_camera;
      if (m.surface_normal_world) {
        p.normal = m.surface_normal_world->normalized();
        p.d_m = -p.normal.dot(m.landed_world_m);
      } else {
        const double n = o.surface_world.normal.norm();
        p.normal = o.surface_world.normal / n;
        p.d_m = o.surface_world.d_m / n;
      }
      // Any axis not along the normal gives the in-plane basis.
      const Eigen::Vector3d a = std::abs(p.normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      p.e1 = p.normal.cross(a).normalized();
      p.e2 = p.normal.cross(p.e1);
      out.push_back(p);
    }
  }
  return out;
}

// The in-plane residual (mm) between where the ray of `c` through the mark's pixel meets its surface
// and where it landed; empty when the ray misses the surface (parallel or behind).
std::optional<Eigen::Vector2d> residual_mm(const PreparedMark& m, const ProjectorCalibration& c) {
  const Eigen::Vector3d ray_p((m.u_px.x() - c.cx_px) / c.fx_px, (m.u_px.y() - c.cy_px) / c.fy_px, 1.0);
  const Eigen::Isometry3d T_world_projector = m.T_world_camera * c.T_camera_projector;
  const Eigen::Vector3d origin = T_world_projector.translation();
  const Eigen::Vector3d dir = T_world_projector.linear() * ray_p;
  const double denom = m.normal.dot(dir);
  if (std::abs(denom) < 1e-9) return std::nullopt;
  const double t = -(m.normal.dot(origin) + m.d_m) / denom;
  if (!(t > 0.0)) return std::nullopt;
  const Eigen::Vector3d diff = origin + t * dir - m.landed_m;
  return Eigen::Vector2d(1000.0 * m.e1.dot(diff), 1000.0 * m.e2.dot(diff));
}

// The selected parameters and how a vector of them becomes a Correction.
enum class Kind { rx, ry, rz, tx, ty, tz, focal_common, focal_x, focal_y, cx, cy };

std::vector<Kind> selected(const CorrectionSettings& s) {
  std::vector<Kind> k;
  if (s.estimate_rotation) k.insert(k.end(), {Kind::rx, Kind::ry, Kind::rz});
  if (s.estimate_translation) k.insert(k.end(), {Kind::tx, Kind::ty, Kind::tz});
  if (s.focal == FocalMode::common) k.push_back(Kind::focal_common);
  if (s.focal == FocalMode::separate) k.insert(k.end(), {Kind::focal_x, Kind::focal_y});
  if (s.estimate_principal_point) k.insert(k.end(), {Kind::cx, Kind::cy});
  return k;
}

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::rx: return "rotation x";
    case Kind::ry: return "rotation y";
    case Kind::rz: return "rotation z";
    case Kind::tx: return "translation x";
    case Kind::ty: return "translation y";
    case Kind::tz: return "translation z";
    case Kind::focal_common: return "focal scale";
    case Kind::focal_x: return "focal x scale";
    case Kind::focal_y: return "focal y scale";
    case Kind::cx: return "cx";
    case Kind::cy: return "cy";
  }
  return "?";
}

// Numeric-derivative step of each kind (rad, m, scale, px): far above rounding, far below the bounds.
double step_of(Kind k) {
  switch (k) {
    case Kind::rx:
    case Kind::ry:
    case Kind::rz: return 1e-6;
    case Kind::tx:
    case Kind::ty:
    case Kind::tz: return 1e-6;
    case Kind::cx:
    case Kind::cy: return 1e-3;
    default: return 1e-6;
  }
}

// The bound of a kind in its own unit, and its value and sigma in the bound's unit.
double bound_of(Kind k, const CorrectionSettings& s) {
  switch (k) {
    case Kind::rx:
    case Kind::ry:
    case Kind::rz: return s.max_rotation_deg;
    case Kind::tx:
    case Kind::ty:
    case Kind::tz: return s.max_translation_mm;
    case Kind::cx:
    case Kind::cy: return s.max_principal_point_px;
    default: return s.max_focal_percent;
  }
}
double to_bound_unit(Kind k, double v) {
  switch (k) {
    case Kind::rx:
    case Kind::ry:
    case Kind::rz: return v * kDegPerRad;
    case Kind::tx:
    case Kind::ty:
    case Kind::tz: return v * 1000.0;
    case Kind::cx:
    case Kind::cy: return v;
    default: return v * 100.0;
  }
}
const char* bound_unit(Kind k) {
  switch (k) {
    case Kind::rx:
    case Kind::ry:
    case Kind::rz: return "deg";
    case Kind::tx:
    case Kind::ty:
    case Kind::tz: return "mm";
    case Kind::cx:
    case Kind::cy: return "px";
    default: return "%";
  }
}

Correction to_correction(const std::vector<Kind>& kinds, const Eigen::VectorXd& x) {
  Correction c;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const double v = x[static_cast<Eigen::Index>(i)];
    switch (kinds[i]) {
      case Kind::rx: c.rotation_rad.x() = v; break;
      case Kind::ry: c.rotation_rad.y() = v; break;
      case Kind::rz: c.rotation_rad.z() = v; break;
      case Kind::tx: c.translation_m.x() = v; break;
      case Kind::ty: c.translation_m.y() = v; break;
      case Kind::tz: c.translation_m.z() = v; break;
      case Kind::focal_common:
        c.focal_x_scale = v;
        c.focal_y_scale = v;
        break;
      case Kind::focal_x: c.focal_x_scale = v; break;
      case Kind::focal_y: c.focal_y_scale = v; break;
      case Kind::cx: c.cx_px = v; break;
      case Kind::cy: c.cy_px = v; break;
    }
  }
  return c;
}

// Robust loss rho(e) and IRLS weight rho'(e) / e of an in-plane distance e (mm).
double loss_of(double e, const CorrectionSettings& s) {
  const double k = s.loss_scale_mm;
  if (s.loss == Loss::cauchy) return 0.5 * k * k * std::log1p((e / k) * (e / k));
  return e <= k ? 0.5 * e * e : k * (e - 0.5 * k);
}
double weight_of(double e, const CorrectionSettings& s) {
  const double k = s.loss_scale_mm;
  if (s.loss == Loss::cauchy) return 1.0 / (1.0 + (e / k) * (e / k));
  return e <= k ? 1.0 : k / e;
}

// All residuals (2 per mark, mm) for parameters x, or empty when a ray misses its surface.
std::optional<Eigen::VectorXd> residuals(const std::vector<PreparedMark>& marks, const ProjectorCalibration& reference,
                                         const std::vector<Kind>& kinds, const Eigen::VectorXd& x) {
  const ProjectorCalibration c = apply_correction(reference, to_correction(kinds, x));
  Eigen::VectorXd r(2 * static_cast<Eigen::Index>(marks.size()));
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const auto e = residual_mm(marks[i], c);
    if (!e) return std::nullopt;
    r.segment<2>(2 * static_cast<Eigen::Index>(i)) = *e;
  }
  return r;
}

double robust_cost(const Eigen::VectorXd& r, const CorrectionSettings& s) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i + 1 < r.size(); i += 2) sum += loss_of(r.segment<2>(i).norm(), s);
  return sum;
}

std::optional<Eigen::MatrixXd> jacobian(const std::vector<PreparedMark>& marks, const ProjectorCalibration& reference,
                                        const std::vector<Kind>& kinds, const Eigen::VectorXd& x) {
  Eigen::MatrixXd J(2 * static_cast<Eigen::Index>(marks.size()), x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = step_of(kinds[static_cast<std::size_t>(j)]);
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const auto rp = residuals(marks, reference, kinds, xp);
    const auto rm = residuals(marks, reference, kinds, xm);
    if (!rp || !rm) return std::nullopt;
    J.col(j) = (*rp - *rm) / (2.0 * h);
  }
  return J;
}

int distinct_poses(const std::vector<Observation>& observations, const CorrectionSettings& s) {
  std::vector<Eigen::Isometry3d> poses;
  for (const Observation& o : observations) {
    if (o.marks.empty()) continue;
    bool is_new = true;
    for (const Eigen::Isometry3d& p : poses) {
      const double dist_m = (p.translation() - o.T_world_camera.translation()).norm();
      const double angle_deg =
          Eigen::AngleAxisd(p.linear().transpose() * o.T_world_camera.linear()).angle() * kDegPerRad;
      if (dist_m < s.min_pose_separation_m && angle_deg < s.min_pose_separation_deg) {
        is_new = false;
        break;
      }
    }
    if (is_new) poses.push_back(o.T_world_camera);
  }
  return static_cast<int>(poses.size());
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double e : v) s += e * e;
  return std::sqrt(s / static_cast<double>(v.size()));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

std::string format(double v, int precision = 3) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

// The Jacobi-scaled normal matrix of J: its conditioning (smallest / largest eigenvalue), the
// scale, its inverse when well conditioned, and the parameters the weakest direction mixes.
struct Conditioning {
  double ratio = 0.0;
  Eigen::VectorXd scale;
  Eigen::MatrixXd scaled_normal;
  std::string weakest;
};

Conditioning conditioning_of(const Eigen::MatrixXd& J, const std::vector<Kind>& kinds) {
  Conditioning c;
  const Eigen::Index n = J.cols();
  const Eigen::MatrixXd N = J.transpose() * J;
  c.scale.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) c.scale[j] = N(j, j) > 0.0 ? 1.0 / std::sqrt(N(j, j)) : 0.0;
  c.scaled_normal = c.scale.asDiagonal() * N * c.scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c.scaled_normal);
  const double largest = eig.eigenvalues().maxCoeff();
  c.ratio = largest > 0.0 && c.scale.minCoeff() > 0.0 ? std::max(eig.eigenvalues().minCoeff(), 0.0) / largest : 0.0;
  // The weakest direction's large components name the parameters it mixes.
  const Eigen::VectorXd v = eig.eigenvectors().col(0).cwiseAbs();
  for (Eigen::Index j = 0; j < n; ++j) {
    if (v[j] < 0.3 * v.maxCoeff() && c.scale[j] > 0.0) continue;
    c.weakest += std::string(c.weakest.empty() ? "" : ", ") + kind_name(kinds[static_cast<std::size_t>(j)]);
  }
  return c;
}

Outcome degenerate_outcome(const Conditioning& c, const CorrectionSettings& s) {
  return Outcome::failure(Code::degenerate, "the marks' layout does not separate " + c.weakest + " (conditioning " +
                                                format(c.ratio) + ", " + format(s.min_conditioning) +
                                                " needed): add poses at other distances and angles");
}

}  // namespace

std::vector<double> mark_residuals_mm(const std::vector<Observation>& observations, const ProjectorCalibration& truth) {
  std::vector<double> out;
  for (const PreparedMark& m : prepare(observations)) {
    const auto e = residual_mm(m, truth);
    if (e) out.push_back(e->norm());
  }
  return out;
}

CorrectionResult estimate_correction(const std::vector<Observation>& observations,
                                     const ProjectorCalibration& reference, const CorrectionSettings& settings) {
  settings.validate();
  CorrectionResult result;
  result.corrected = reference;
  if (const std::string bad = invalid_input(observations, reference); !bad.empty()) {
    result.outcome = Outcome::failure(Code::invalid_input, bad);
    return result;
  }
  const std::vector<Kind> kinds = selected(settings);
  if (kinds.empty()) {
    result.outcome = Outcome::failure(Code::invalid_input, "no parameter is selected for estimation");
    return result;
  }
  // Usable: drawn in front of the projector and hit by the reference ray.
  std::vector<PreparedMark> marks;
  for (const PreparedMark& m : prepare(observations)) {
    if (residual_mm(m, reference)) marks.push_back(m);
  }
  result.marks = static_cast<int>(marks.size());
  result.poses = distinct_poses(observations, settings);
  if (result.marks < settings.min_marks) {
    result.outcome = Outcome::failure(Code::insufficient_data, std::to_string(result.marks) + " usable marks, " +
                                                                   std::to_string(settings.min_marks) + " needed");
    return result;
  }
  if (result.poses < settings.min_poses) {
    result.outcome = Outcome::failure(Code::insufficient_data, std::to_string(result.poses) + " distinct poses, " +
                                                                   std::to_string(settings.min_poses) + " needed");
    return result;
  }

  // Robust Levenberg-Marquardt: iteratively reweighted normal equations with Marquardt's damping.
  const Eigen::Index n = static_cast<Eigen::Index>(kinds.size());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd r = *residuals(marks, reference, kinds, x);
  const Eigen::VectorXd r_before = r;
  {
    std::vector<double> before;
    for (Eigen::Index i = 0; i + 1 < r.size(); i += 2) before.push_back(r.segment<2>(i).norm());
    result.rms_before_mm = rms(before);
    result.median_before_mm = median(before);
  }
  // A layout that leaves a direction free at the start is not fitted (the fit would wander along it).
  if (const auto J0 = jacobian(marks, reference, kinds, x)) {
    const Conditioning c0 = conditioning_of(*J0, kinds);
    if (!(c0.ratio >= settings.min_conditioning)) {
      result.normal_conditioning = c0.ratio;
      result.outcome = degenerate_outcome(c0, settings);
      return result;
    }
  }
  double cost = robust_cost(r, settings);
  double lambda = 1e-3;
  bool converged = false;
  int iteration = 0;
  for (; iteration < settings.max_iterations && !converged; ++iteration) {
    const auto J = jacobian(marks, reference, kinds, x);
    if (!J) break;
    Eigen::VectorXd w(r.size());
    for (Eigen::Index i = 0; i + 1 < r.size(); i += 2) {
      w.segment<2>(i).setConstant(weight_of(r.segment<2>(i).norm(), settings));
    }
    const Eigen::MatrixXd H = J->transpose() * w.asDiagonal() * *J;
    const Eigen::VectorXd g = J->transpose() * (w.asDiagonal() * r);
    const double diag_floor = 1e-12 * std::max(H.diagonal().maxCoeff(), 1e-300);
    bool stepped = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd A = H;
      for (Eigen::Index j = 0; j < n; ++j) A(j, j) += lambda * std::max(H(j, j), diag_floor);
      const Eigen::VectorXd dx = A.ldlt().solve(-g);
      const Eigen::VectorXd x_new = x + dx;
      const auto r_new = dx.allFinite() ? residuals(marks, reference, kinds, x_new) : std::nullopt;
      const double cost_new = r_new ? robust_cost(*r_new, settings) : std::numeric_limits<double>::infinity();
      if (cost_new < cost) {
        converged = (cost - cost_new) < settings.convergence_tolerance * cost;
        x = x_new;
        r = *r_new;
        cost = cost_new;
        lambda = std::max(lambda / 10.0, 1e-12);
        stepped = true;
        break;
      }
      lambda *= 10.0;
    }
    // No step lowers the cost: the minimum within rounding.
    if (!stepped) converged = true;
  }
  result.iterations = iteration;
  result.correction = to_correction(kinds, x);
  result.corrected = apply_correction(reference, result.correction);

  // Per-mark residuals, inliers, RMS before and after over the inliers.
  std::vector<double> before, after;
  std::vector<Eigen::Index> inlier_marks;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const Eigen::Index row = 2 * static_cast<Eigen::Index>(i);
    MarkResidual mr;
    mr.observation = marks[i].observation;
    mr.mark = marks[i].mark;
    mr.before_mm = r_before.segment<2>(row).norm();
    mr.after_mm = r.segment<2>(row).norm();
    mr.inlier = mr.after_mm <= settings.outlier_threshold_mm;
    if (mr.inlier) {
      before.push_back(mr.before_mm);
      after.push_back(mr.after_mm);
      inlier_marks.push_back(static_cast<Eigen::Index>(i));
    }
    result.residuals.push_back(mr);
  }
  result.inliers = static_cast<int>(inlier_marks.size());
  result.rms_before_mm = rms(before);
  result.rms_after_mm = rms(after);
  result.median_before_mm = median(before);
  result.median_after_mm = median(after);
  if (result.inliers < settings.min_marks || 2 * result.inliers <= n) {
    result.outcome = Outcome::failure(Code::insufficient_data, std::to_string(result.inliers) + " inliers of " +
                                                                   std::to_string(result.marks) + " marks, " +
                                                                   std::to_string(settings.min_marks) + " needed");
    return result;
  }

  // Uncertainty and conditioning from the inliers' Jacobian at the solution.
  const auto J_all = jacobian(marks, reference, kinds, x);
  if (!J_all) {
    result.outcome = Outcome::failure(Code::internal_error, "a mark's ray misses its surface at the solution");
    return result;
  }
  Eigen::MatrixXd J(2 * static_cast<Eigen::Index>(inlier_marks.size()), n);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < inlier_marks.size(); ++i) {
    J.middleRows<2>(2 * static_cast<Eigen::Index>(i)) = J_all->middleRows<2>(2 * inlier_marks[i]);
    sum_sq += r.segment<2>(2 * inlier_marks[i]).squaredNorm();
  }
  const Conditioning cond = conditioning_of(J, kinds);
  result.normal_conditioning = cond.ratio;
  if (!(cond.ratio >= settings.min_conditioning)) {
    result.outcome = degenerate_outcome(cond, settings);
    return result;
  }
  const double variance = sum_sq / static_cast<double>(J.rows() - n);
  const Eigen::MatrixXd cov =
      variance * cond.scale.asDiagonal() * cond.scaled_normal.inverse() * cond.scale.asDiagonal();
  Eigen::VectorXd sigma = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  result.sigma = to_correction(kinds, sigma);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Kind k = kinds[static_cast<std::size_t>(j)];
    const double s_bound = to_bound_unit(k, sigma[j]);
    if (s_bound > settings.max_sigma_fraction * bound_of(k, settings)) {
      result.outcome = Outcome::failure(
          Code::degenerate, std::string("the marks do not constrain ") + kind_name(k) + ": 1-sigma " + format(s_bound) +
                                " " + bound_unit(k) + ", at most " +
                                format(settings.max_sigma_fraction * bound_of(k, settings)) + " allowed");
      return result;
    }
  }
  if (!converged) {
    result.outcome = Outcome::failure(Code::not_converged,
                                      std::to_string(settings.max_iterations) + " iterations without convergence");
    return result;
  }

  // Bounds on the correction, then never make things worse.
  const Correction& c = result.correction;
  const double t_mm = 1000.0 * c.translation_m.norm();
  const double r_deg = kDegPerRad * c.rotation_rad.norm();
  const double f_pct = 100.0 * std::max(std::abs(c.focal_x_scale), std::abs(c.focal_y_scale));
  const double pp_px = std::max(std::abs(c.cx_px), std::abs(c.cy_px));
  std::string exceeded;
  if (t_mm > settings.max_translation_mm) {
    exceeded = "translation " + format(t_mm) + " mm > max_translation_mm " + format(settings.max_translation_mm);
  } else if (r_deg > settings.max_rotation_deg) {
    exceeded = "rotation " + format(r_deg) + " deg > max_rotation_deg " + format(settings.max_rotation_deg);
  } else if (f_pct > settings.max_focal_percent) {
    exceeded = "focal change " + format(f_pct) + " % > max_focal_percent " + format(settings.max_focal_percent);
  } else if (pp_px > settings.max_principal_point_px) {
    exceeded = "principal point move " + format(pp_px) + " px > max_principal_point_px " +
               format(settings.max_principal_point_px);
  }
  if (!exceeded.empty()) {
    result.outcome = Outcome::failure(Code::quality_gate, "the correction exceeds its bound: " + exceeded);
    return result;
  }
  if (!(result.rms_after_mm < (1.0 - settings.min_improvement_fraction) * result.rms_before_mm)) {
    result.outcome = Outcome::failure(
        Code::quality_gate, "the correction does not lower the residual enough: RMS " + format(result.rms_before_mm) +
                                " mm before, " + format(result.rms_after_mm) + " mm after (must be below " +
                                format((1.0 - settings.min_improvement_fraction) * result.rms_before_mm) + ")");
    return result;
  }
  result.outcome = Outcome::success();
  return result;
}

const char* state_name(CorrectorState state) {
  switch (state) {
    case CorrectorState::collecting: return "collecting";
    case CorrectorState::verifying: return "verifying";
    case CorrectorState::accepted: return "accepted";
    case CorrectorState::rolled_back: return "rolled_back";
  }
  return "?";
}

Corrector::Corrector(const ProjectorCalibration& initial, const CorrectorSettings& settings)
    : settings_(settings), current_(initial), replaced_(initial) {
  settings_.validate();
  last_outcome_ = Outcome::failure(Code::insufficient_data, "no observation yet");
}

bool Corrector::add(const Observation& observation) {
  window_.push_back(observation);
  while (static_cast<int>(window_.size()) > settings_.max_observations) window_.pop_front();
  while (!window_.empty() && observation.stamp_s - window_.front().stamp_s > settings_.max_age_s) window_.pop_front();
  if (state_ == CorrectorState::verifying) {
    judge_pending();
    return state_ == CorrectorState::rolled_back;
  }
  const int before = applied_;
  estimate();
  return applied_ != before;
}

void Corrector::judge_pending() {
  // Both hypotheses on the same later marks: "the corrected calibration is the projector" against
  // "the replaced one is"; a mark far off under both is an outlier of the measurement, not evidence.
  std::vector<Observation> later;
  for (const Observation& o : window_) {
    if (o.stamp_s > applied_stamp_s_) later.push_back(o);
  }
  const std::vector<PreparedMark> marks = prepare(later);
  std::vector<double> corrected, replaced;
  for (const PreparedMark& m : marks) {
    const auto a = residual_mm(m, current_);
    const auto b = residual_mm(m, replaced_);
    if (!a || !b) continue;
    const double ea = a->norm(), eb = b->norm();
    if (std::min(ea, eb) > settings_.estimator.outlier_threshold_mm) continue;
    corrected.push_back(ea);
    replaced.push_back(eb);
  }
  if (static_cast<int>(corrected.size()) < settings_.verify_min_marks) return;
  verify_rms_corrected_mm_ = rms(corrected);
  verify_rms_replaced_mm_ = rms(replaced);
  const std::string figures = "on " + std::to_string(corrected.size()) + " later marks RMS " +
                              format(verify_rms_corrected_mm_) + " mm with the correction, " +
                              format(verify_rms_replaced_mm_) + " mm with the calibration it replaced";
  if (verify_rms_corrected_mm_ > (1.0 + settings_.rollback_margin) * verify_rms_replaced_mm_) {
    current_ = replaced_;
    state_ = CorrectorState::rolled_back;
    ++rollbacks_;
    last_outcome_ = Outcome::failure(Code::quality_gate, "correction rolled back: " + figures);
    // The observations the bad correction came from are suspect: estimate again from later ones only.
    while (!window_.empty() && window_.front().stamp_s <= applied_stamp_s_) window_.pop_front();
  } else {
    state_ = CorrectorState::accepted;
    last_outcome_ = Outcome{Code::ok, "correction kept: " + figures};
  }
}

void Corrector::estimate() {
  const std::vector<Observation> observations(window_.begin(), window_.end());
  CorrectionResult r = estimate_correction(observations, current_, settings_.estimator);
  last_outcome_ = r.outcome;
  if (r.outcome.ok()) {
    replaced_ = current_;
    current_ = r.corrected;
    applied_stamp_s_ = observations.back().stamp_s;
    state_ = CorrectorState::verifying;
    ++applied_;
    verify_rms_corrected_mm_ = 0.0;
    verify_rms_replaced_mm_ = 0.0;
  }
  last_estimate_ = std::move(r);
}

}  // namespace mpar::projection_correction
