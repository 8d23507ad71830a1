// SPDX-License-Identifier: Apache-2.0
#include "mpar/conversions/geometry.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mpar::conv {

geometry_msgs::msg::Transform to_transform_msg(const Eigen::Isometry3d& T) {
  geometry_msgs::msg::Transform m;
  m.translation().x(T.translation().x());
  m.translation().y(T.translation().y());
  m.translation().z(T.translation().z());
  const Eigen::Quaterniond q(T.rotation());
  m.rotation().x(q.x());
  m.rotation().y(q.y());
  m.rotation().z(q.z());
  m.rotation().w(q.w());
  return m;
}

Eigen::Isometry3d from_transform_msg(const geometry_msgs::msg::Transform& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(m.rotation().w(), m.rotation().x(), m.rotation().y(), m.rotation().z())
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(m.translation().x(), m.translation().y(), m.translation().z());
  return T;
}

geometry_msgs::msg::Pose to_pose_msg(const Eigen::Isometry3d& T) {
  const auto t = to_transform_msg(T);
  geometry_msgs::msg::Pose p;
  p.position().x(t.translation().x());
  p.position().y(t.translation().y());
  p.position().z(t.translation().z());
  p.orientation().x(t.rotation().x());
  p.orientation().y(t.rotation().y());
  p.orientation().z(t.rotation().z());
  p.orientation().w(t.rotation().w());
  return p;
}

Eigen::Isometry3d from_pose_msg(const geometry_msgs::msg::Pose& p) {
  geometry_msgs::msg::Transform t;
  t.translation().x(p.position().x());
  t.translation().y(p.position().y());
  t.translation().z(p.position().z());
  t.rotation(p.orientation());
  return from_transform_msg(t);
}

sensor_msgs::msg::CameraInfo to_camera_info(const Eigen::Matrix3d& K, const Eigen::VectorXd& distortion,
                                            std::uint32_t width, std::uint32_t height) {
  sensor_msgs::msg::CameraInfo info;
  info.width(width);
  info.height(height);
  info.distortion_model("plumb_bob");
  info.d(std::vector<double>(distortion.data(), distortion.data() + distortion.size()));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      info.k()[static_cast<std::size_t>(r * 3 + c)] = K(r, c);
      info.r()[static_cast<std::size_t>(r * 3 + c)] = r == c ? 1.0 : 0.0;
      info.p()[static_cast<std::size_t>(r * 4 + c)] = K(r, c);
    }
  }
  return info;
}

Eigen::Matrix3d camera_matrix(const sensor_msgs::msg::CameraInfo& info) {
  Eigen::Matrix3d K;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) K(r, c) = info.k()[static_cast<std::size_t>(r * 3 + c)];
  }
  if (!K.allFinite()) throw std::invalid_argument("camera_info.k has a non-finite entry");
  if (K(0, 0) <= 0.0 || K(1, 1) <= 0.0) {
    throw std::invalid_argument("camera_info.k: focal lengths must be positive (fx=" + std::to_string(K(0, 0)) +
                                ", fy=" + std::to_string(K(1, 1)) + ")");
  }
  if (info.width() == 0 || info.height() == 0)
    throw std::invalid_argument("camera_info: width and height must be positive");
  return K;
}

}  // namespace mpar::conv
