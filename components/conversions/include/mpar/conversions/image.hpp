// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

#include <sensor_msgs/msg/Image.h>

namespace mpar::conv {

/// An image message that cannot be read as asked: the message names the rule it breaks.
class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// OpenCV type for a ROS encoding ("mono8" -> CV_8UC1, "bgr8" -> CV_8UC3, "32FC1" -> CV_32FC1, ...).
/// Throws ImageError for encodings MPAR does not handle.
int cv_type(const std::string& encoding);

/// Copies `image` into a new message with the given encoding (which must fit the Mat's type).
std::unique_ptr<sensor_msgs::msg::Image> to_image_msg(const cv::Mat& image, const std::string& encoding);

/// A read-only view of the message's pixels, no copy. Throws ImageError if the encoding is not
/// handled, the step is too small or the data is shorter than height * step. The view is valid
/// while the message lives.
cv::Mat view(const sensor_msgs::msg::Image& msg);

/// The pixels as mono8 (converting bgr8/rgb8), for detectors. Copies only when converting.
cv::Mat to_mono8(const sensor_msgs::msg::Image& msg);

}  // namespace mpar::conv
