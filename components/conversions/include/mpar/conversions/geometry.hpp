// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>

#include <geometry_msgs/msg/Pose.h>
#include <geometry_msgs/msg/Transform.h>
#include <sensor_msgs/msg/CameraInfo.h>

namespace mpar::conv {

geometry_msgs::msg::Transform to_transform_msg(const Eigen::Isometry3d& T);
Eigen::Isometry3d from_transform_msg(const geometry_msgs::msg::Transform& msg);
geometry_msgs::msg::Pose to_pose_msg(const Eigen::Isometry3d& T);
Eigen::Isometry3d from_pose_msg(const geometry_msgs::msg::Pose& msg);

/// A pinhole camera_info (plumb_bob, no rectification) from intrinsics and distortion.
sensor_msgs::msg::CameraInfo to_camera_info(const Eigen::Matrix3d& K, const Eigen::VectorXd& distortion,
                                            std::uint32_t width, std::uint32_t height);
/// K from a camera_info; throws std::invalid_argument for a zero or negative focal length or
/// a non-finite entry (naming the field).
Eigen::Matrix3d camera_matrix(const sensor_msgs::msg::CameraInfo& info);

}  // namespace mpar::conv
