// SPDX-License-Identifier: Apache-2.0
#include "synthetic_view.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace mpar::planar_pose::testing {

Eigen::Isometry3d look_at_wall(double distance_m, double yaw_rad, double pitch_rad, const Eigen::Vector3d& target) {
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d position = target + turn * Eigen::Vector3d(0, 0, distance_m);
  const Eigen::Vector3d z = (target - position).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

std::vector<TagObservation> observe(const TagMap& map, const CameraInfo& camera,
                                    const Eigen::Isometry3d& T_world_camera, double noise_px, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, noise_px);
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  std::vector<TagObservation> out;
  for (const auto& tag : map.tags) {
    std::vector<Eigen::Vector2d> ideal;
    bool in_front = true;
    for (const auto& corner : tag.corners_world_m) {
      const Eigen::Vector3d p = T_camera_world * corner;
      in_front = in_front && p.z() > 0.05;
      const Eigen::Vector3d q = camera.K * p;
      ideal.emplace_back(q.x() / q.z(), q.y() / q.z());
    }
    if (!in_front) continue;
    const auto distorted = distort_pixels(camera, ideal);
    TagObservation obs;
    obs.id = tag.id;
    obs.family = map.family;
    bool inside = true;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector2d p = distorted[static_cast<std::size_t>(k)];
      inside = inside && p.x() >= 0 && p.y() >= 0 && p.x() <= camera.width_px - 1 && p.y() <= camera.height_px - 1;
      if (noise_px > 0) p += Eigen::Vector2d(noise(rng), noise(rng));
      obs.corners_px[k] = p;
    }
    if (inside) out.push_back(obs);
  }
  return out;
}

namespace {

std::optional<Eigen::Vector3d> wall_point(const Eigen::Isometry3d& T_world_camera, const Eigen::Matrix3d& k,
                                          const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d ray = T_world_camera.linear() * (k.inverse() * pixel.homogeneous());
  const Eigen::Vector3d origin = T_world_camera.translation();
  if (std::abs(ray.z()) < 1e-12) return std::nullopt;
  const double s = -origin.z() / ray.z();
  if (s <= 0) return std::nullopt;
  return origin + s * ray;
}

}  // namespace

double wall_transfer_error_m(const Eigen::Isometry3d& T_world_camera_estimated,
                             const Eigen::Isometry3d& T_world_camera_true, const CameraInfo& camera) {
  double worst = 0.0;
  const Eigen::Isometry3d T_camera_world = T_world_camera_true.inverse();
  for (int i = 0; i <= 8; ++i) {
    for (int j = 0; j <= 4; ++j) {
      const Eigen::Vector3d wall(-0.5 + 0.125 * i, -0.3 + 0.15 * j, 0.0);
      const Eigen::Vector3d p = T_camera_world * wall;
      if (p.z() <= 0) continue;
      const Eigen::Vector2d px = (camera.K * p).hnormalized();
      const auto b = wall_point(T_world_camera_estimated, camera.K, px);
      if (b) worst = std::max(worst, (wall - *b).norm());
    }
  }
  return worst;
}

CameraInfo test_camera() {
  CameraInfo c;
  c.camera_name = "test";
  c.width_px = 1280;
  c.height_px = 720;
  c.K << 1000, 0, 639.5, 0, 1000, 359.5, 0, 0, 1;
  c.D = {0, 0, 0, 0, 0};
  return c;
}

double rotation_error_rad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

}  // namespace mpar::planar_pose::testing
