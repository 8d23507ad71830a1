// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <sensor_msgs/msg/CameraInfo.h>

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

}  // namespace mpar::node_common
