#include <mpar/sim_rig/rig.hpp>

#include <cmath>

namespace mpar::sim_rig {
namespace {

bool is_rigid(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return T.matrix().allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0;
}

}  // namespace

std::vector<std::string> RigCalibration::violations(const std::string& p) const {
  std::vector<std::string> out;
  for (const auto& [key, k] : {std::pair<const char*, const render::PinholeIntrinsics*>{"rgb_camera.", &rgb_camera},
                               {"depth_camera.", &depth_camera},
                               {"projector.", &projector}}) {
    const auto v = k->violations(p + key);
    out.insert(out.end(), v.begin(), v.end());
  }
  if (!is_rigid(T_camera_projector)) out.push_back(p + "T_camera_projector: must be a finite rigid transform");
  if (!is_rigid(T_camera_depth)) out.push_back(p + "T_camera_depth: must be a finite rigid transform");
  return out;
}

std::vector<std::string> RigDescription::violations() const {
  std::vector<std::string> out = truth.violations("");
  const auto given_v = given.violations("given_calibration.");
  out.insert(out.end(), given_v.begin(), given_v.end());
  auto rule = [&](bool ok, const std::string& text) {
    if (!ok) out.push_back(text);
  };
  rule(lighting.ambient >= 0.0 && lighting.ambient <= 10.0, "lighting.ambient: must be in [0, 10]");
  rule(lighting.projector_brightness >= 0.0 && lighting.projector_brightness <= 10.0,
       "lighting.projector_brightness: must be in [0, 10]");
  rule(image_noise.exposure > 0.0 && image_noise.exposure <= 100.0, "image_noise.exposure: must be in (0, 100]");
  rule(image_noise.blur_sigma_px >= 0.0 && image_noise.blur_sigma_px <= 20.0, "image_noise.blur_sigma_px: must be in [0, 20]");
  rule(image_noise.gaussian_sigma >= 0.0 && image_noise.gaussian_sigma <= 100.0,
       "image_noise.gaussian_sigma: must be in [0, 100] grey levels");
  rule(depth_noise.sigma_a_m >= 0.0 && depth_noise.sigma_a_m <= 1.0, "depth_noise.sigma_a_m: must be in [0, 1]");
  rule(depth_noise.sigma_b_per_m >= 0.0 && depth_noise.sigma_b_per_m <= 1.0, "depth_noise.sigma_b_per_m: must be in [0, 1]");
  if (projector_focal_change.enabled) {
    rule(projector_focal_change.reference_distance_m > 0.0, "projector_focal_change.reference_distance_m: must be > 0");
    rule(std::abs(projector_focal_change.relative_change_per_m) < 0.5,
         "projector_focal_change.relative_change_per_m: must be in (-0.5, 0.5)");
  }
  const TrajectorySettings& t = trajectory;
  switch (t.type) {
    case TrajectoryType::fixed:
      rule(!t.fixed.T_world_anchor.empty(), "trajectory.fixed.poses: needs at least one pose");
      rule(t.fixed.dwell_s > 0.0, "trajectory.fixed.dwell_s: must be > 0");
      for (std::size_t i = 0; i < t.fixed.T_world_anchor.size(); ++i) {
        rule(is_rigid(t.fixed.T_world_anchor[i]), "trajectory.fixed.poses[" + std::to_string(i) + "]: must be rigid");
      }
      break;
    case TrajectoryType::sweep:
      rule(std::abs(t.sweep.surface_normal.norm() - 1.0) < 1e-6, "trajectory.sweep.surface_normal: must be a unit vector");
      rule(std::abs(t.sweep.up.norm() - 1.0) < 1e-6, "trajectory.sweep.up: must be a unit vector");
      rule(std::abs(t.sweep.up.dot(t.sweep.surface_normal)) < 0.99, "trajectory.sweep.up: must not be parallel to surface_normal");
      rule(!t.sweep.distances_m.empty(), "trajectory.sweep.distances_m: needs at least one distance");
      for (double d : t.sweep.distances_m) rule(d > 0.0, "trajectory.sweep.distances_m: every distance must be > 0");
      rule(!t.sweep.angles_deg.empty(), "trajectory.sweep.angles_deg: needs at least one angle");
      for (double a : t.sweep.angles_deg) rule(std::abs(a) < 89.0, "trajectory.sweep.angles_deg: every angle must be in (-89, 89)");
      rule(t.sweep.dwell_s > 0.0, "trajectory.sweep.dwell_s: must be > 0");
      break;
    case TrajectoryType::random:
      rule(is_rigid(t.random.T_world_centre), "trajectory.random.centre: must be rigid");
      rule((t.random.amplitude_m.array() >= 0.0).all(), "trajectory.random.amplitude_m: must be >= 0");
      rule((t.random.amplitude_deg.array() >= 0.0).all() && (t.random.amplitude_deg.array() < 90.0).all(),
           "trajectory.random.amplitude_deg: must be in [0, 90)");
      rule(t.random.period_min_s > 0.0, "trajectory.random.period_min_s: must be > 0");
      rule(t.random.period_max_s >= t.random.period_min_s, "trajectory.random.period_max_s: must be >= period_min_s");
      rule(t.random.components >= 1 && t.random.components <= 16, "trajectory.random.components: must be in [1, 16]");
      break;
  }
  return out;
}

}  // namespace mpar::sim_rig
