// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <sensor_msgs/msg/CameraInfo.h>

#include <Eigen/Core>

#include <mpar/conversions/geometry.hpp>
#include <mpar/planar_pose/camera_info.hpp>

namespace mpar::node_common {

/// The calibration carried by a sensor_msgs/CameraInfo (not validated: call validate()).
/// Header-only; node-side so that the planar_pose core stays free of message types.
inline planar_pose::CameraInfo from_camera_info_msg(const sensor_msgs::msg::CameraInfo& m) {
  planar_pose::CameraInfo c;
  c.camera_name = m.header().frame_id();
  c.width_px = static_cast<int>(m.width());
  c.height_px = static_cast<int>(m.height());
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      c.K(r, k) = m.k()[static_cast<std::size_t>(r * 3 + k)];
      c.R(r, k) = m.r()[static_cast<std::size_t>(r * 3 + k)];
    }
    for (int k = 0; k < 4; ++k) c.P(r, k) = m.p()[static_cast<std::size_t>(r * 4 + k)];
  }
  c.distortion_model = m.distortion_model().empty() ? "plumb_bob" : m.distortion_model();
  c.D = m.d();
  return c;
}

/// The whole calibration as loaded (distortion model, R and P included), not a pinhole rebuilt
/// from K: downstream undistortion must see exactly what the file says. What a driver publishes
/// from a camera_info file (camera_capture; the sim_rig's given_calibration_dir).
inline sensor_msgs::msg::CameraInfo to_camera_info_msg(const planar_pose::CameraInfo& c, const std::string& frame_id) {
  Eigen::VectorXd d(static_cast<Eigen::Index>(c.D.size()));
  for (std::size_t i = 0; i < c.D.size(); ++i) d(static_cast<Eigen::Index>(i)) = c.D[i];
  sensor_msgs::msg::CameraInfo info =
      conv::to_camera_info(c.K, d, static_cast<std::uint32_t>(c.width_px), static_cast<std::uint32_t>(c.height_px));
  info.distortion_model(c.distortion_model);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) info.r()[static_cast<std::size_t>(r * 3 + k)] = c.R(r, k);
    for (int k = 0; k < 4; ++k) info.p()[static_cast<std::size_t>(r * 4 + k)] = c.P(r, k);
  }
  info.header().frame_id(frame_id);
  return info;
}

}  // namespace mpar::node_common
