// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/rig.hpp>
#include <mpar/sim_rig/scene.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpar::sim_rig {
namespace {

bool is_rigid(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  return T.matrix().allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         R.determinant() > 0.0;
}

// [x, y, z, roll, pitch, yaw] (m, deg; R = Rz Ry Rx) of a pose, as the table lists poses.
std::vector<double> pose_numbers(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const double deg = 180.0 / M_PI;
  const Eigen::Vector3d t = T.translation();
  std::vector<double> out{t.x(),
                          t.y(),
                          t.z(),
                          std::atan2(R(2, 1), R(2, 2)) * deg,
                          std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * deg,
                          std::atan2(R(1, 0), R(0, 0)) * deg};
  for (double& x : out) x += 0.0;  // -0.0 (asin(-0)) reads as 0.0
  return out;
}

Eigen::Isometry3d pose_from_numbers(const double* v) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy_deg(Eigen::Vector3d(v[3], v[4], v[5]));
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

void expect_size(const std::vector<double>& v, std::size_t n, const char* what) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string(what) + " needs " + std::to_string(n) + " numbers, got " +
                                std::to_string(v.size()));
  }
}

// A 3-vector member of a trajectory block as a list of 3 numbers.
template <class Block>
params::Field<TrajectorySettings> vector3(std::string name, Block TrajectorySettings::*block,
                                          Eigen::Vector3d Block::*member, std::string unit, std::string doc) {
  return params::computed<TrajectorySettings, std::vector<double>>(
      std::move(name), std::move(unit), std::move(doc),
      [block, member](const TrajectorySettings& s) {
        const Eigen::Vector3d& v = s.*block.*member;
        return std::vector<double>{v.x(), v.y(), v.z()};
      },
      [block, member](TrajectorySettings& s, const std::vector<double>& v) {
        expect_size(v, 3, "a vector");
        s.*block.*member = Eigen::Vector3d(v[0], v[1], v[2]);
      });
}

// A column of the motion segments as a list; setting it resizes the list to the column's length.
template <class Stored, class T>
params::Field<TrajectorySettings> segment_column(std::string name, T MotionSegment::*member, std::string unit,
                                                 std::string doc) {
  return params::computed<TrajectorySettings, std::vector<Stored>>(
      std::move(name), std::move(unit), std::move(doc),
      [member](const TrajectorySettings& s) {
        std::vector<Stored> out;
        for (const MotionSegment& m : s.motion.segments) out.push_back(static_cast<Stored>(m.*member));
        return out;
      },
      [member](TrajectorySettings& s, const std::vector<Stored>& v) {
        s.motion.segments.resize(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) s.motion.segments[i].*member = static_cast<T>(v[i]);
      });
}

const std::vector<std::pair<std::string, MotionKind>>& motion_kind_names() {
  static const std::vector<std::pair<std::string, MotionKind>> names = {
      {"lateral", MotionKind::lateral}, {"turn", MotionKind::turn}, {"stop_and_go", MotionKind::stop_and_go}};
  return names;
}

}  // namespace

const char* motion_kind_name(MotionKind kind) {
  for (const auto& [name, k] : motion_kind_names()) {
    if (k == kind) return name.c_str();
  }
  return "?";
}

bool motion_kind_from_name(const std::string& name, MotionKind& kind) {
  for (const auto& [n, k] : motion_kind_names()) {
    if (n == name) {
      kind = k;
      return true;
    }
  }
  return false;
}

Eigen::Isometry3d default_T_base_camera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy_deg(Eigen::Vector3d(-90.0, 0.0, 0.0));
  return T;
}

Eigen::Isometry3d T_world_camera_of_anchor(const RigDescription& rig, const Eigen::Isometry3d& T_world_anchor) {
  switch (rig.trajectory.anchor) {
    case TrajectoryAnchor::camera: return T_world_anchor;
    case TrajectoryAnchor::projector: return T_world_anchor * rig.truth.T_camera_projector.inverse();
    case TrajectoryAnchor::base: return T_world_anchor * rig.T_base_camera;
  }
  return T_world_anchor;
}

const params::Table<TrajectorySettings>& trajectory_parameters() {
  using S = TrajectorySettings;
  static const params::Table<S> table = {
      params::choice(
          "type", &S::type,
          {{"fixed", TrajectoryType::fixed},
           {"sweep", TrajectoryType::sweep},
           {"random", TrajectoryType::random},
           {"motion", TrajectoryType::motion}},
          "fixed: a list of poses; sweep: distances x angles in front of a target; random: smooth seeded motion; "
          "motion: lateral / turn / stop-and-go segments of a robot base"),
      params::choice("anchor", &S::anchor,
                     {{"camera", TrajectoryAnchor::camera},
                      {"projector", TrajectoryAnchor::projector},
                      {"base", TrajectoryAnchor::base}},
                     "the rig frame the trajectory moves; the others follow through the true extrinsics (base: "
                     "camera = base * T_base_camera)"),
      params::field("loop", &S::loop, "",
                    "fixed / sweep / motion: start again after the last pose or segment (else hold it)"),
      params::computed<S, std::vector<double>>(
          "fixed.poses", "m, deg",
          "fixed: T_world_anchor visited in order, [x, y, z, roll, pitch, yaw] per pose (the file also takes "
          "{eye_m, target_m, up})",
          [](const S& s) {
            std::vector<double> out;
            for (const auto& T : s.fixed.T_world_anchor) {
              const auto p = pose_numbers(T);
              out.insert(out.end(), p.begin(), p.end());
            }
            return out;
          },
          [](S& s, const std::vector<double>& v) {
            if (v.size() % 6 != 0)
              throw std::invalid_argument("poses need 6 numbers each, got " + std::to_string(v.size()));
            s.fixed.T_world_anchor.clear();
            for (std::size_t i = 0; i < v.size(); i += 6) s.fixed.T_world_anchor.push_back(pose_from_numbers(&v[i]));
          }),
      params::field("fixed.dwell_s", &S::fixed, &FixedTrajectory::dwell_s, "s", "fixed: time spent at each pose")
          .above(0.0),
      vector3("sweep.target_m", &S::sweep, &SweepTrajectory::target_m, "m",
              "sweep: the world point every pose looks at"),
      vector3("sweep.surface_normal", &S::sweep, &SweepTrajectory::surface_normal, "",
              "sweep: unit direction from the target to the 0-degree poses"),
      vector3("sweep.up", &S::sweep, &SweepTrajectory::up, "",
              "sweep: unit axis the viewing direction turns about, not parallel to surface_normal"),
      params::field("sweep.distances_m", &S::sweep, &SweepTrajectory::distances_m, "m",
                    "sweep: optical centre to target, outer loop (at least one)")
          .above(0.0),
      params::field("sweep.angles_deg", &S::sweep, &SweepTrajectory::angles_deg, "deg",
                    "sweep: rotations of the viewing direction about up, inner loop (at least one)")
          .range(-89.0, 89.0),
      params::field("sweep.dwell_s", &S::sweep, &SweepTrajectory::dwell_s, "s", "sweep: time spent at each pose")
          .above(0.0),
      params::computed<S, std::vector<double>>(
          "random.centre", "m, deg",
          "random: T_world_anchor the motion starts at and stays around, [x, y, z, roll, pitch, yaw] (the file also "
          "takes {eye_m, target_m, up})",
          [](const S& s) { return pose_numbers(s.random.T_world_centre); },
          [](S& s, const std::vector<double>& v) {
            expect_size(v, 6, "a pose");
            s.random.T_world_centre = pose_from_numbers(v.data());
          }),
      vector3("random.amplitude_m", &S::random, &RandomTrajectory::amplitude_m, "m",
              "random: bound of the offset along each world axis")
          .at_least(0.0),
      vector3("random.amplitude_deg", &S::random, &RandomTrajectory::amplitude_deg, "deg",
              "random: bound of roll, pitch, yaw about the anchor's own axes")
          .range(0.0, 90.0),
      params::field("random.period_min_s", &S::random, &RandomTrajectory::period_min_s, "s",
                    "random: shortest period of the sinusoids: faster motion when lower")
          .above(0.0),
      params::field("random.period_max_s", &S::random, &RandomTrajectory::period_max_s, "s",
                    "random: longest period of the sinusoids (>= period_min_s)")
          .above(0.0),
      params::field("random.components", &S::random, &RandomTrajectory::components, "",
                    "random: sinusoids summed per degree of freedom: less periodic when higher")
          .range(1, 16),
      params::computed<S, std::vector<double>>(
          "motion.start", "m, deg",
          "motion: T_world_anchor at t = 0, [x, y, z, roll, pitch, yaw]; for base: x along the wall, z up (the "
          "file also takes {eye_m, target_m, up})",
          [](const S& s) { return pose_numbers(s.motion.T_world_start); },
          [](S& s, const std::vector<double>& v) {
            expect_size(v, 6, "a pose");
            s.motion.T_world_start = pose_from_numbers(v.data());
          }),
      params::computed<S, std::vector<std::string>>(
          "motion.segments.kind", "",
          "motion: per segment, run in order: lateral (back and forth along x), turn (yaw about z), stop_and_go",
          [](const S& s) {
            std::vector<std::string> out;
            for (const MotionSegment& m : s.motion.segments) out.emplace_back(motion_kind_name(m.kind));
            return out;
          },
          [](S& s, const std::vector<std::string>& v) {
            std::vector<MotionKind> kinds(v.size());
            for (std::size_t i = 0; i < v.size(); ++i) {
              if (!motion_kind_from_name(v[i], kinds[i])) {
                throw std::invalid_argument("\"" + v[i] + "\" is not a motion segment kind");
              }
            }
            s.motion.segments.resize(v.size());
            for (std::size_t i = 0; i < v.size(); ++i) s.motion.segments[i].kind = kinds[i];
          })
          .one_of({"lateral", "turn", "stop_and_go"}),
      segment_column<std::string>("motion.segments.name", &MotionSegment::name, "",
                                  "motion: per segment, the phase name Trajectory::phase() reports (not empty)"),
      segment_column<double>("motion.segments.duration_s", &MotionSegment::duration_s, "s",
                             "motion: per segment, > 0: the repetitions that make it last closest to this (0: use "
                             "repetitions)")
          .at_least(0.0),
      segment_column<std::int64_t>("motion.segments.repetitions", &MotionSegment::repetitions, "",
                                   "motion: per segment, when duration_s is 0: full strokes (lateral, turn) or drives "
                                   "(stop_and_go, >= 1)")
          .range(0, 1000),
      segment_column<double>("motion.segments.speed_mps", &MotionSegment::speed_mps, "m/s",
                             "motion: per segment, lateral / stop_and_go cruise speed")
          .range(0.001, 3.0),
      segment_column<double>("motion.segments.accel_mps2", &MotionSegment::accel_mps2, "m/s^2",
                             "motion: per segment, lateral / stop_and_go acceleration and deceleration (no velocity "
                             "steps)")
          .range(0.01, 10.0),
      segment_column<double>("motion.segments.travel_m", &MotionSegment::travel_m, "m",
                             "motion: per segment, lateral full stroke; x stays within +-travel_m / 2 of the start "
                             "(>= 2 speed^2 / accel)")
          .range(0.001, 20.0),
      segment_column<double>("motion.segments.cruise_s", &MotionSegment::cruise_s, "s",
                             "motion: per segment, stop_and_go time at speed per drive")
          .range(0.0, 100.0),
      segment_column<double>("motion.segments.stop_s", &MotionSegment::stop_s, "s",
                             "motion: per segment, stop_and_go standing time after each drive")
          .range(0.0, 100.0),
      segment_column<double>("motion.segments.yaw_rate_deg_s", &MotionSegment::yaw_rate_deg_s, "deg/s",
                             "motion: per segment, turn cruise yaw rate")
          .range(0.01, 360.0),
      segment_column<double>("motion.segments.yaw_accel_deg_s2", &MotionSegment::yaw_accel_deg_s2, "deg/s^2",
                             "motion: per segment, turn angular acceleration at the reversals")
          .range(0.01, 3600.0),
      segment_column<double>("motion.segments.yaw_span_deg", &MotionSegment::yaw_span_deg, "deg",
                             "motion: per segment, turn yaw swings over +-this about the start (>= rate^2 / accel)")
          .range(0.01, 90.0),
  };
  return table;
}

std::vector<std::string> TrajectorySettings::violations(const std::string& p) const {
  std::vector<std::string> out = params::violations(trajectory_parameters(), *this, p);
  auto rule = [&](bool ok, const std::string& text) {
    if (!ok) out.push_back(p + text);
  };
  switch (type) {
    case TrajectoryType::fixed:
      rule(!fixed.T_world_anchor.empty(), "fixed.poses: needs at least one pose");
      for (std::size_t i = 0; i < fixed.T_world_anchor.size(); ++i) {
        rule(is_rigid(fixed.T_world_anchor[i]), "fixed.poses[" + std::to_string(i) + "]: must be rigid");
      }
      break;
    case TrajectoryType::sweep:
      rule(std::abs(sweep.surface_normal.norm() - 1.0) < 1e-6, "sweep.surface_normal: must be a unit vector");
      rule(std::abs(sweep.up.norm() - 1.0) < 1e-6, "sweep.up: must be a unit vector");
      rule(std::abs(sweep.up.dot(sweep.surface_normal)) < 0.99, "sweep.up: must not be parallel to surface_normal");
      rule(!sweep.distances_m.empty(), "sweep.distances_m: needs at least one distance");
      rule(!sweep.angles_deg.empty(), "sweep.angles_deg: needs at least one angle");
      break;
    case TrajectoryType::random:
      rule(is_rigid(random.T_world_centre), "random.centre: must be rigid");
      rule(!(random.period_max_s < random.period_min_s), "random.period_max_s: must be >= period_min_s");
      break;
    case TrajectoryType::motion:
      rule(is_rigid(motion.T_world_start), "motion.start: must be rigid");
      rule(!motion.segments.empty(), "motion.segments: needs at least one segment");
      for (std::size_t i = 0; i < motion.segments.size(); ++i) {
        const MotionSegment& m = motion.segments[i];
        const std::string at = "motion.segments[" + std::to_string(i) + "].";
        rule(!m.name.empty(), at + "name: must not be empty");
        rule(!(m.duration_s > 0.0 && m.repetitions > 0), at + "duration_s: give duration_s or repetitions, not both");
        if (m.kind == MotionKind::lateral) {
          rule(!(0.5 * m.travel_m < m.speed_mps * m.speed_mps / m.accel_mps2),
               at + "travel_m: must be >= 2 speed_mps^2 / accel_mps2 (the half strokes reach the speed)");
        } else if (m.kind == MotionKind::turn) {
          rule(!(m.yaw_span_deg < m.yaw_rate_deg_s * m.yaw_rate_deg_s / m.yaw_accel_deg_s2),
               at + "yaw_span_deg: must be >= yaw_rate_deg_s^2 / yaw_accel_deg_s2 (the half strokes reach the rate)");
        } else {
          rule(m.duration_s > 0.0 || m.repetitions >= 1, at + "repetitions: stop_and_go needs duration_s or >= 1");
        }
      }
      break;
  }
  return out;
}

void TrajectorySettings::validate(const std::string& source) const {
  params::throw_if_any(source.empty() ? "trajectory settings" : source, violations(""));
}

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
  rule(lighting.projector_gamma > 0.0 && lighting.projector_gamma <= 5.0,
       "lighting.projector_gamma: must be in (0, 5]");
  rule(image_noise.exposure > 0.0 && image_noise.exposure <= 100.0, "image_noise.exposure: must be in (0, 100]");
  rule(image_noise.blur_sigma_px >= 0.0 && image_noise.blur_sigma_px <= 20.0,
       "image_noise.blur_sigma_px: must be in [0, 20]");
  rule(image_noise.gaussian_sigma >= 0.0 && image_noise.gaussian_sigma <= 100.0,
       "image_noise.gaussian_sigma: must be in [0, 100] grey levels");
  rule(depth_noise.sigma_a_m >= 0.0 && depth_noise.sigma_a_m <= 1.0, "depth_noise.sigma_a_m: must be in [0, 1]");
  rule(depth_noise.sigma_b_per_m >= 0.0 && depth_noise.sigma_b_per_m <= 1.0,
       "depth_noise.sigma_b_per_m: must be in [0, 1]");
  if (projector_focal_change.enabled) {
    rule(projector_focal_change.reference_distance_m > 0.0, "projector_focal_change.reference_distance_m: must be > 0");
    rule(std::abs(projector_focal_change.relative_change_per_m) < 0.5,
         "projector_focal_change.relative_change_per_m: must be in (-0.5, 0.5)");
  }
  const auto trajectory_v = trajectory.violations("trajectory.");
  out.insert(out.end(), trajectory_v.begin(), trajectory_v.end());
  rule(is_rigid(T_base_camera), "base.T_base_camera: must be a finite rigid transform");
  for (const auto& v : {odometry.violations("odometry."), imu.violations("imu.")})
    out.insert(out.end(), v.begin(), v.end());
  return out;
}

}  // namespace mpar::sim_rig
