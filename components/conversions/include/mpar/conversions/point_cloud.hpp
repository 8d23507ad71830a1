// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>

#include <opencv2/core.hpp>

#include <sensor_msgs/msg/PointCloud2.h>

namespace mpar::conv {

/// An organized xyz float32 cloud from a CV_32FC3 image of points (NaN where nothing returned).
std::unique_ptr<sensor_msgs::msg::PointCloud2> to_cloud_msg(const cv::Mat& xyz);

/// The xyz points of a PointCloud2 with float32 x, y, z fields, as a CV_32FC3 Mat of
/// height x width (a copy). Throws std::invalid_argument naming the missing field or the
/// inconsistent size.
cv::Mat from_cloud_msg(const sensor_msgs::msg::PointCloud2& msg);

}  // namespace mpar::conv
