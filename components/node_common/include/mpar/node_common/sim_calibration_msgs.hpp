// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <sensor_msgs/msg/CameraInfo.h>
#include <tf2_msgs/msg/TFMessage.h>
#include <mpar/conversions/geometry.hpp>

#include <mpar/renderer/camera_model.hpp>
#include <mpar/sim_rig/rig.hpp>

namespace mpar::node_common {

/// A pinhole camera_info (no distortion) for `intrinsics`. Header-only and node-side: the sim
/// core library stays free of message types; the sim_rig node, benchmarks and tests include this.
inline sensor_msgs::msg::CameraInfo camera_info_msg(const render::PinholeIntrinsics& intrinsics,
                                                    const std::string& frame_id) {
  auto info =
      conv::to_camera_info(intrinsics.K(), Eigen::VectorXd::Zero(5), static_cast<std::uint32_t>(intrinsics.width),
                           static_cast<std::uint32_t>(intrinsics.height));
  info.header().frame_id(frame_id);
  return info;
}

/// The rig's static calibration as tf_static publishes it: camera -> projector and
/// camera -> depth, stamped zero.
inline tf2_msgs::msg::TFMessage calibration_tf_static(const sim_rig::RigCalibration& calibration,
                                                      const std::string& camera_frame,
                                                      const std::string& projector_frame,
                                                      const std::string& depth_frame) {
  tf2_msgs::msg::TFMessage statics;
  auto add = [&](const Eigen::Isometry3d& T, const std::string& child) {
    geometry_msgs::msg::TransformStamped t;
    t.header().frame_id(camera_frame);
    t.child_frame_id(child);
    t.transform(conv::to_transform_msg(T));
    statics.transforms().push_back(t);
  };
  add(calibration.T_camera_projector, projector_frame);
  add(calibration.T_camera_depth, depth_frame);
  return statics;
}

}  // namespace mpar::node_common
