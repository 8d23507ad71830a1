// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hand-built inputs for the evaluator's core tests: a wall in code (no scene file), the
// experiment-3 projector intrinsics and poses in front of the wall.
#include <cmath>

#include <Eigen/Geometry>

#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/scene.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>

namespace mpar::projection_evaluator::test {

/// A 4 m x 4 m wall in the plane world z = 0, facing +z, centred on the origin; optionally a
/// 5 cm cube centred at `occluder_m`.
inline sim_rig::RayCaster wall(const Eigen::Vector3d* occluder_m = nullptr) {
  sim_rig::SceneDescription s;
  s.name = "test_wall";
  sim_rig::PlaneItem p;
  p.name = "wall";
  p.size_m = Eigen::Vector2d(4.0, 4.0);
  s.planes.push_back(p);
  if (occluder_m) {
    sim_rig::BoxItem b;
    b.name = "occluder";
    b.centre_m = *occluder_m;
    b.size_m = Eigen::Vector3d(0.05, 0.05, 0.05);
    s.boxes.push_back(b);
  }
  return sim_rig::RayCaster(s);
}

/// 1920x1080, fx = fy = 1536 px, principal point at the image centre.
inline render::PinholeIntrinsics projector_intrinsics() {
  render::PinholeIntrinsics k;
  k.fx = k.fy = 1536.0;
  k.cx = 959.5;
  k.cy = 539.5;
  k.width = 1920;
  k.height = 1080;
  return k;
}

/// T_world_projector of a projector at (0, 0, distance_m) looking straight at the wall: optical
/// z = world -z, x = world x, y = world -y (a rotation of pi about world x).
inline Eigen::Isometry3d frontal(double distance_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  T.translation() = Eigen::Vector3d(0.0, 0.0, distance_m);
  return T;
}

}  // namespace mpar::projection_evaluator::test
