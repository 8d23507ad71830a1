// SPDX-License-Identifier: Apache-2.0
#pragma once

// Test-only helpers: an area-uniform model sampler (stand-in for the bim_model library) and
// depth frames of the simulator at chosen poses.

#include <Eigen/Geometry>
#include <cmath>
#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/scene_geometry.hpp>
#include <mpar/sim_rig/sim_rig.hpp>
#include <random>
#include <string>
#include <vector>

namespace mpar::icp::test {

inline std::string params_file(const std::string& name) { return std::string(MPAR_PARAMS_DIR) + "/" + name; }

struct ModelCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;
};

/// Points on every non-decal triangle of the scene's meshes, area-uniform with on average one
/// point per spacing_m², with the triangle's unit normal.
inline ModelCloud sample_scene(const sim_rig::SceneDescription& scene, double spacing_m, unsigned seed = 7) {
  ModelCloud out;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double density = 1.0 / (spacing_m * spacing_m);
  for (const render::Mesh& mesh : sim_rig::build_scene_meshes(scene)) {
    if (mesh.decal_layer > 0) continue;  // coplanar with its host: would only duplicate points
    for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
      const Eigen::Vector3d a = mesh.positions_m[mesh.indices[k]].cast<double>();
      const Eigen::Vector3d b = mesh.positions_m[mesh.indices[k + 1]].cast<double>();
      const Eigen::Vector3d c = mesh.positions_m[mesh.indices[k + 2]].cast<double>();
      const Eigen::Vector3d cr = (b - a).cross(c - a);
      const double area = 0.5 * cr.norm();
      if (area <= 0.0) continue;
      const Eigen::Vector3f n = (cr / cr.norm()).cast<float>();
      const double expected = area * density;
      int count = static_cast<int>(expected);
      if (u01(rng) < expected - count) ++count;
      for (int i = 0; i < count; ++i) {
        double s = u01(rng), t = u01(rng);
        if (s + t > 1.0) {
          s = 1.0 - s;
          t = 1.0 - t;
        }
        out.points.push_back((a + s * (b - a) + t * (c - a)).cast<float>());
        out.normals.push_back(n);
      }
    }
  }
  return out;
}

/// Organized CV_32FC3 depth points → vector (NaN points kept, as a PointCloud2 would carry them).
inline std::vector<Eigen::Vector3f> to_points(const cv::Mat& xyz) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(xyz.total());
  for (int v = 0; v < xyz.rows; ++v)
    for (int u = 0; u < xyz.cols; ++u) {
      const cv::Vec3f p = xyz.at<cv::Vec3f>(v, u);
      out.emplace_back(p[0], p[1], p[2]);
    }
  return out;
}

struct Frame {
  std::vector<Eigen::Vector3f> points_depth;
  Eigen::Isometry3d T_world_depth;  // truth
  double stamp_s;
};

/// Depth frames of `scene` with the shipped rig, the RGB camera at `T_world_camera[i]` (one per
/// frame), stamps i * dt_s. `with_noise` keeps the rig's Kinect-like depth noise.
inline std::vector<Frame> render_frames(const sim_rig::SceneDescription& scene,
                                        const std::vector<Eigen::Isometry3d>& T_world_camera, bool with_noise,
                                        double dt_s = 1.0 / 30.0) {
  sim_rig::RigDescription rig = sim_rig::load_rig(params_file("sim_rig.yaml"));
  rig.image_noise = sim_rig::ImageNoise{};
  if (!with_noise) rig.depth_noise = sim_rig::DepthNoise{};
  rig.trajectory.type = sim_rig::TrajectoryType::fixed;
  rig.trajectory.anchor = sim_rig::TrajectoryAnchor::camera;
  rig.trajectory.loop = false;
  rig.trajectory.fixed.T_world_anchor = T_world_camera;
  rig.trajectory.fixed.dwell_s = 1.0;
  sim_rig::SimRig sim(scene, rig);
  std::vector<Frame> frames;
  for (std::size_t i = 0; i < T_world_camera.size(); ++i) {
    const sim_rig::SimFrame f = sim.step(static_cast<double>(i) + 0.5);
    frames.push_back({to_points(f.depth_points_xyz), f.T_world_depth, static_cast<double>(i) * dt_s});
  }
  return frames;
}

/// The corner scene's default view: the RGB camera ~2 m from the corner, looking into it.
inline Eigen::Isometry3d corner_view(double dx = 0.0, double dy = 0.0, double dz = 0.0) {
  return render::look_at({1.7 + dx, 1.5 + dy, 1.3 + dz}, {0.4, 0.4, 0.35}, {0.0, 0.0, 1.0});
}

/// T moved by `translation_m` along a seeded random direction and turned by `rotation_deg` about
/// a seeded random axis (through the frame origin).
inline Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, double translation_m, double rotation_deg,
                                   unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d dir = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
  Eigen::Isometry3d out = T;
  out.linear() = Eigen::AngleAxisd(rotation_deg * 3.14159265358979323846 / 180.0, axis).toRotationMatrix() * T.linear();
  out.translation() += translation_m * dir;
  return out;
}

}  // namespace mpar::icp::test
