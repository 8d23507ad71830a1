// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <mpar/params/param_table.hpp>
#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/motion_sensor_settings.hpp>

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace mpar::sim_rig {

/// Intrinsics and extrinsics of the rig. Extrinsics follow docs/frames.md: T_camera_projector maps
/// projector-optical coordinates into camera-optical coordinates.
struct RigCalibration {
  render::PinholeIntrinsics rgb_camera;
  render::PinholeIntrinsics depth_camera;
  render::PinholeIntrinsics projector;
  Eigen::Isometry3d T_camera_projector = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_camera_depth = Eigen::Isometry3d::Identity();

  std::vector<std::string> violations(const std::string& key_prefix) const;
};

struct RigLighting {
  double ambient = 0.35;              ///< ambient irradiance relative to white
  double projector_brightness = 0.8;  ///< projector white irradiance relative to white
  /// Projector response: a frame's grey g lights the scene with (g / 255)^projector_gamma of
  /// white, (0, 5]. 1 = linear (the frame is passed on unchanged); real projectors are ~2.2.
  /// Applied per channel to the 8-bit frame by a lookup table, so the light stays 8-bit: greys
  /// below ~15 give no light at 2.2.
  double projector_gamma = 1.0;
};

/// Camera image formation after rendering: exposure scales irradiance (in the shader, before the
/// 8-bit clamp), then Gaussian optical blur, then additive Gaussian sensor noise, then rounding.
struct ImageNoise {
  double exposure = 1.0;
  double blur_sigma_px = 0.0;   ///< 0 = no blur
  double gaussian_sigma = 0.0;  ///< in 8-bit grey levels; 0 = no noise
};

/// Kinect-like depth noise: z' = z + N(0, sigma_z), sigma_z = sigma_a_m + sigma_b_per_m * z².
struct DepthNoise {
  double sigma_a_m = 0.0;
  double sigma_b_per_m = 0.0;
};

/// Short-throw focus effect (paper §4.3.2): the true projector focal lengths become
/// f * (1 + relative_change_per_m * (d - reference_distance_m)), d = distance along the
/// projector's principal ray to the scene. The given calibration keeps the nominal value.
struct ProjectorFocalChange {
  bool enabled = false;
  double reference_distance_m = 1.0;
  double relative_change_per_m = 0.0;
};

enum class TrajectoryType { fixed, sweep, random, motion };
/// Which rig frame the trajectory moves; the others follow through the true extrinsics (and, for
/// `base`, through RigDescription::T_base_camera: camera = base * T_base_camera).
enum class TrajectoryAnchor { camera, projector, base };

struct FixedTrajectory {
  std::vector<Eigen::Isometry3d> T_world_anchor;  ///< visited in order
  double dwell_s = 1.0;                           ///< time spent at each pose
};

/// Poses looking at `target_m` from `distances_m` (optical centre to target) and `angles_deg`
/// (rotation of the viewing direction about `up`, relative to `surface_normal`), distance-major.
struct SweepTrajectory {
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d surface_normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  std::vector<double> distances_m{1.0};
  std::vector<double> angles_deg{0.0};
  double dwell_s = 1.0;
};

/// Smooth bounded motion around `centre`: each of the 6 degrees of freedom is a sum of
/// `components` sinusoids with seeded random periods in [period_min_s, period_max_s] and phases,
/// weighted to stay within ±amplitude; starts at the centre at t = 0. Translation is along world
/// axes, rotation (roll, pitch, yaw) about the anchor's own axes.
struct RandomTrajectory {
  Eigen::Isometry3d T_world_centre = Eigen::Isometry3d::Identity();
  Eigen::Vector3d amplitude_m{0.05, 0.05, 0.05};
  Eigen::Vector3d amplitude_deg{2.0, 2.0, 2.0};
  double period_min_s = 4.0;
  double period_max_s = 12.0;
  int components = 3;
};

/// The kinds of segment of a `motion` trajectory.
enum class MotionKind {
  lateral,     ///< back and forth along the anchor's x axis (parallel to the wall)
  turn,        ///< yaw back and forth about the anchor's z axis (vertical for base_link)
  stop_and_go  ///< drive, stop, stand, drive back, ... along the anchor's x axis
};

/// One segment of a `motion` trajectory. Every segment starts and ends at rest, so segments join
/// with continuous pose and velocity; the speed (yaw rate) profile is trapezoidal: it ramps at
/// accel_mps2 (yaw_accel_deg_s2), never steps.
/// lateral: strokes along x of travel_m / 2 out, then `repetitions` full strokes of travel_m
/// alternating in direction, then back to the start: x stays within +-travel_m / 2 of the start.
/// turn: the same with yaw over +-yaw_span_deg. stop_and_go: `repetitions` times drive
/// (accelerate to speed_mps, cruise cruise_s, decelerate) then stand stop_s; odd repetitions drive
/// +x, even ones -x back, so an even count ends at the start.
struct MotionSegment {
  MotionKind kind = MotionKind::lateral;
  std::string name;                ///< the phase name Trajectory::phase() reports, e.g. "lateral_0.5"
  double duration_s = 0.0;         ///< > 0: repetitions chosen so the segment lasts closest to this
  int repetitions = 0;             ///< used when duration_s is 0 (lateral / turn: full strokes, >= 0; stop_and_go >= 1)
  double speed_mps = 0.5;          ///< lateral, stop_and_go: cruise speed
  double accel_mps2 = 1.0;         ///< lateral, stop_and_go: acceleration and deceleration
  double travel_m = 0.8;           ///< lateral: length of a full stroke
  double cruise_s = 0.5;           ///< stop_and_go: time at speed per drive
  double stop_s = 1.0;             ///< stop_and_go: standing time after each drive
  double yaw_rate_deg_s = 20.0;    ///< turn: cruise yaw rate
  double yaw_accel_deg_s2 = 40.0;  ///< turn: angular acceleration at the reversals
  double yaw_span_deg = 15.0;      ///< turn: the yaw swings over +-this about the start
};

/// "lateral", "turn", "stop_and_go" (the rig file's and the table's names).
const char* motion_kind_name(MotionKind kind);
/// Sets `kind` and returns true if `name` is one of motion_kind_name()'s names.
bool motion_kind_from_name(const std::string& name, MotionKind& kind);

/// Segments run one after the other from `T_world_start` (each starts where the last ended).
struct MotionTrajectory {
  Eigen::Isometry3d T_world_start = Eigen::Isometry3d::Identity();  ///< of the anchor at t = 0
  std::vector<MotionSegment> segments;
};

/// The `trajectory` block of a rig file (trajectory_parameters() has every key's rule and doc).
struct TrajectorySettings {
  TrajectoryType type = TrajectoryType::fixed;
  TrajectoryAnchor anchor = TrajectoryAnchor::camera;
  bool loop = true;  ///< fixed/sweep/motion: start again after the last pose or segment (else hold it)
  FixedTrajectory fixed;
  SweepTrajectory sweep;
  RandomTrajectory random;
  MotionTrajectory motion;

  /// Every rule the settings break, each as "<key_prefix><key> ...: <rule>": the table's rules on
  /// every block, and the cross-field rules (unit axes, rigid poses, period order) on the block
  /// `type` selects.
  std::vector<std::string> violations(const std::string& key_prefix) const;
  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "") const;
};

/// The parameter table of TrajectorySettings, keys as in the rig file's `trajectory` block
/// ("sweep.distances_m", ...). Poses are [x, y, z (m), roll, pitch, yaw (deg)] per pose
/// (R = Rz Ry Rx); vectors are [x, y, z]. The rig loader takes the type and anchor names from it,
/// validate() and the README table come from it. A trajectory is fixed for a run.
const params::Table<TrajectorySettings>& trajectory_parameters();

/// The default pose of the camera on the robot base (REP 103 base_link: x forward, y left, z up):
/// at the base origin, looking level to the left (camera z = base +y, camera x = base x, camera
/// y = base -z), so a base driving along a wall on its left sees the wall.
Eigen::Isometry3d default_T_base_camera();

/// The simulated rig: true and given calibration, lighting, noise, trajectory and seed.
struct RigDescription {
  std::string source_file;
  std::uint32_t seed = 1;  ///< drives all noise and the random trajectory
  RigCalibration truth;
  RigCalibration given;  ///< what the pipeline is told (may differ to study calibration error)
  RigLighting lighting;
  ImageNoise image_noise;
  DepthNoise depth_noise;
  ProjectorFocalChange projector_focal_change;
  TrajectorySettings trajectory;
  /// Camera on the robot base (rig key `base: {T_base_camera: pose}`, optional, default
  /// default_T_base_camera()). One value for truth and given calibration: the sim publishes it as is.
  Eigen::Isometry3d T_base_camera = default_T_base_camera();
  OdometryModelSettings odometry;  ///< rig key `odometry:` (optional, every key optional)
  ImuModelSettings imu;            ///< rig key `imu:` (optional, every key optional)

  std::vector<std::string> violations() const;
};

/// The true camera pose for the trajectory anchor's pose T_world_anchor: through the true
/// T_camera_projector for `projector`, through T_base_camera for `base`.
Eigen::Isometry3d T_world_camera_of_anchor(const RigDescription& rig, const Eigen::Isometry3d& T_world_anchor);

/// Reads and validates a rig file (see params/sim_rig.yaml). Throws std::invalid_argument naming
/// the file and every missing, unknown, mistyped or invalid key.
RigDescription load_rig(const std::string& file);

}  // namespace mpar::sim_rig
