// SPDX-License-Identifier: Apache-2.0
#include <mpar/sim_rig/rig.hpp>
#include <mpar/sim_rig/scene.hpp>

#include "yaml_params.hpp"

#include <algorithm>
#include <stdexcept>

namespace mpar::sim_rig {
namespace {

void read_intrinsics(MapReader& parent, const std::string& key, render::PinholeIntrinsics& k) {
  auto r = parent.map(key, true);
  if (!r) return;
  r->read("width", k.width, true);
  r->read("height", k.height, true);
  r->read("fx", k.fx, true);
  r->read("fy", k.fy, true);
  r->read("cx", k.cx, true);
  r->read("cy", k.cy, true);
  r->read("near_m", k.near_m, false);
  r->read("far_m", k.far_m, false);
  r->finish();
}

// A pose is either {translation_m, rotation_rpy_deg} or a look-at {eye_m, target_m, up}.
void read_pose_map(MapReader& r, Eigen::Isometry3d& T) {
  const bool look = r.has("eye_m") || r.has("target_m") || r.has("up");
  if (look) {
    Eigen::Vector3d eye = Eigen::Vector3d::Zero(), target = Eigen::Vector3d::UnitZ(), up = -Eigen::Vector3d::UnitY();
    r.read("eye_m", eye, true);
    r.read("target_m", target, true);
    r.read("up", up, true);
    if (r.has("translation_m") || r.has("rotation_rpy_deg")) {
      r.errors().add(r.path(), "give either eye_m/target_m/up or translation_m/rotation_rpy_deg, not both");
    }
    r.finish();
    try {
      T = render::look_at(eye, target, up);
    } catch (const std::invalid_argument& e) {
      r.errors().add(r.path(), e.what());
    }
    return;
  }
  Eigen::Vector3d t = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  r.read("translation_m", t, true);
  r.read("rotation_rpy_deg", rpy, false);
  r.finish();
  T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy_deg(rpy);
  T.translation() = t;
}

void read_pose(MapReader& parent, const std::string& key, Eigen::Isometry3d& T, bool required) {
  if (auto r = parent.map(key, required)) read_pose_map(*r, T);
}

void read_calibration(MapReader& r, RigCalibration& c, bool extrinsics_block) {
  read_intrinsics(r, "rgb_camera", c.rgb_camera);
  read_intrinsics(r, "depth_camera", c.depth_camera);
  read_intrinsics(r, "projector", c.projector);
  if (extrinsics_block) {
    if (auto e = r.map("true_extrinsics", true)) {
      read_pose(*e, "T_camera_projector", c.T_camera_projector, true);
      read_pose(*e, "T_camera_depth", c.T_camera_depth, true);
      e->finish();
    }
  } else {
    read_pose(r, "T_camera_projector", c.T_camera_projector, true);
    read_pose(r, "T_camera_depth", c.T_camera_depth, true);
  }
}

// Every key of an optional block of numbers, by the names of its table (all doubles).
template <class S>
void read_number_block(MapReader& parent, const std::string& key, const params::Table<S>& table, S& settings) {
  auto r = parent.map(key, false);
  if (!r) return;
  for (const params::Field<S>& f : table) {
    double value = std::get<double>(f.get(settings));
    r->read(f.name, value, false);
    f.set(settings, params::Value(value));
  }
  r->finish();
}

void read_motion(MapReader& m, MotionTrajectory& motion) {
  read_pose(m, "start", motion.T_world_start, true);
  for (MapReader& r : m.map_list("segments", true)) {
    MotionSegment seg;
    std::string kind;
    r.read("kind", kind, true);
    if (!kind.empty() && !motion_kind_from_name(kind, seg.kind)) {
      r.errors().add(r.path_of("kind"), "must be one of lateral, turn, stop_and_go (got '" + kind + "')");
    }
    r.read("name", seg.name, true);
    r.read("duration_s", seg.duration_s, false);
    r.read("repetitions", seg.repetitions, false);
    // Only the keys of the segment's kind: another kind's key is reported as unknown.
    if (seg.kind == MotionKind::turn) {
      r.read("yaw_rate_deg_s", seg.yaw_rate_deg_s, false);
      r.read("yaw_accel_deg_s2", seg.yaw_accel_deg_s2, false);
      r.read("yaw_span_deg", seg.yaw_span_deg, false);
    } else {
      r.read("speed_mps", seg.speed_mps, false);
      r.read("accel_mps2", seg.accel_mps2, false);
      if (seg.kind == MotionKind::lateral) {
        r.read("travel_m", seg.travel_m, false);
      } else {
        r.read("cruise_s", seg.cruise_s, false);
        r.read("stop_s", seg.stop_s, false);
      }
    }
    r.finish();
    motion.segments.push_back(seg);
  }
  m.finish();
}

}  // namespace

RigDescription load_rig(const std::string& file) {
  ErrorList errors(file);
  RigDescription rig;
  rig.source_file = file;
  const auto node = load_yaml_map(file, errors);
  errors.throw_if_any("rig file");
  MapReader root(*node, "", &errors);
  int seed = 1;
  root.read("seed", seed, true);
  if (seed < 0) errors.add("seed", "must be >= 0");
  rig.seed = static_cast<std::uint32_t>(seed);
  read_calibration(root, rig.truth, true);
  if (auto g = root.map("given_calibration", true)) {
    read_calibration(*g, rig.given, false);
    g->finish();
  }
  if (auto l = root.map("lighting", true)) {
    l->read("ambient", rig.lighting.ambient, true);
    l->read("projector_brightness", rig.lighting.projector_brightness, true);
    l->read("projector_gamma", rig.lighting.projector_gamma, false);
    l->finish();
  }
  if (auto n = root.map("image_noise", false)) {
    n->read("exposure", rig.image_noise.exposure, false);
    n->read("blur_sigma_px", rig.image_noise.blur_sigma_px, false);
    n->read("gaussian_sigma", rig.image_noise.gaussian_sigma, false);
    n->finish();
  }
  if (auto n = root.map("depth_noise", false)) {
    n->read("sigma_a_m", rig.depth_noise.sigma_a_m, false);
    n->read("sigma_b_per_m", rig.depth_noise.sigma_b_per_m, false);
    n->finish();
  }
  if (auto f = root.map("projector_focal_change", false)) {
    f->read("enabled", rig.projector_focal_change.enabled, true);
    f->read("reference_distance_m", rig.projector_focal_change.reference_distance_m, false);
    f->read("relative_change_per_m", rig.projector_focal_change.relative_change_per_m, false);
    f->finish();
  }
  if (auto t = root.map("trajectory", true)) {
    TrajectorySettings& ts = rig.trajectory;
    // type and anchor by the table's names; the struct's value is the default.
    std::string type;  // as written: an unknown type requires no block
    for (const char* key : {"type", "anchor"}) {
      const params::Field<TrajectorySettings>& f = *params::find(trajectory_parameters(), key);
      std::string name = std::get<std::string>(f.get(ts));
      t->read(key, name, f.name == "type");
      if (f.name == "type") type = name;
      std::string known;
      for (const auto& c : f.choices) known += (known.empty() ? "" : ", ") + c;
      if (std::find(f.choices.begin(), f.choices.end(), name) == f.choices.end()) {
        errors.add(t->path_of(key), "must be one of " + known + " (got '" + name + "')");
      } else {
        f.set(ts, name);
      }
    }
    t->read("loop", ts.loop, false);
    // Only the selected block is required, but every block present is checked.
    if (auto f = t->map("fixed", ts.type == TrajectoryType::fixed && type == "fixed")) {
      f->read("dwell_s", ts.fixed.dwell_s, false);
      for (MapReader& p : f->map_list("poses", true)) {
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        read_pose_map(p, T);
        ts.fixed.T_world_anchor.push_back(T);
      }
      f->finish();
    }
    if (auto s = t->map("sweep", type == "sweep")) {
      s->read("target_m", ts.sweep.target_m, true);
      s->read("surface_normal", ts.sweep.surface_normal, true);
      s->read("up", ts.sweep.up, true);
      s->read("distances_m", ts.sweep.distances_m, true);
      s->read("angles_deg", ts.sweep.angles_deg, true);
      s->read("dwell_s", ts.sweep.dwell_s, false);
      s->finish();
    }
    if (auto r = t->map("random", type == "random")) {
      read_pose(*r, "centre", ts.random.T_world_centre, true);
      r->read("amplitude_m", ts.random.amplitude_m, false);
      r->read("amplitude_deg", ts.random.amplitude_deg, false);
      r->read("period_min_s", ts.random.period_min_s, false);
      r->read("period_max_s", ts.random.period_max_s, false);
      r->read("components", ts.random.components, false);
      r->finish();
    }
    if (auto m = t->map("motion", type == "motion")) read_motion(*m, ts.motion);
    t->finish();
  }
  if (auto b = root.map("base", false)) {
    read_pose(*b, "T_base_camera", rig.T_base_camera, true);
    b->finish();
  }
  read_number_block(root, "odometry", odometry_model_parameters(), rig.odometry);
  read_number_block(root, "imu", imu_model_parameters(), rig.imu);
  root.finish();
  errors.add_all(rig.violations());
  errors.throw_if_any("rig file");
  return rig;
}

}  // namespace mpar::sim_rig
