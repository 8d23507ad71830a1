// SPDX-License-Identifier: Apache-2.0
#include "mpar/conversions/image.hpp"

#include <cstring>

#include <opencv2/imgproc.hpp>

namespace mpar::conv {

int cv_type(const std::string& encoding) {
  if (encoding == "mono8" || encoding == "8UC1") return CV_8UC1;
  if (encoding == "bgr8" || encoding == "rgb8" || encoding == "8UC3") return CV_8UC3;
  if (encoding == "bgra8" || encoding == "rgba8" || encoding == "8UC4") return CV_8UC4;
  if (encoding == "mono16" || encoding == "16UC1") return CV_16UC1;
  if (encoding == "32FC1") return CV_32FC1;
  throw ImageError("image encoding '" + encoding +
                   "' is not supported (supported: mono8, bgr8, rgb8, bgra8, rgba8, mono16, 16UC1, 32FC1)");
}

std::unique_ptr<sensor_msgs::msg::Image> to_image_msg(const cv::Mat& image, const std::string& encoding) {
  if (image.type() != cv_type(encoding)) {
    throw ImageError("cannot publish a Mat of type " + std::to_string(image.type()) + " as '" + encoding + "'");
  }
  auto msg = std::make_unique<sensor_msgs::msg::Image>();
  msg->height(static_cast<std::uint32_t>(image.rows));
  msg->width(static_cast<std::uint32_t>(image.cols));
  msg->encoding(encoding);
  msg->is_bigendian(0);
  const std::size_t row = image.cols * image.elemSize();
  msg->step(static_cast<std::uint32_t>(row));
  msg->data().resize(row * static_cast<std::size_t>(image.rows));
  if (image.isContinuous()) {
    std::memcpy(msg->data().data(), image.data, msg->data().size());
  } else {
    for (int r = 0; r < image.rows; ++r) std::memcpy(msg->data().data() + row * r, image.ptr(r), row);
  }
  return msg;
}

cv::Mat view(const sensor_msgs::msg::Image& msg) {
  const int type = cv_type(msg.encoding());
  const std::size_t min_step = static_cast<std::size_t>(msg.width()) * CV_ELEM_SIZE(type);
  if (msg.width() == 0 || msg.height() == 0) throw ImageError("image is empty (width or height is 0)");
  if (msg.step() < min_step) {
    throw ImageError("image step " + std::to_string(msg.step()) + " is less than width * pixel size " +
                     std::to_string(min_step));
  }
  if (msg.data().size() < static_cast<std::size_t>(msg.step()) * msg.height()) {
    throw ImageError("image data has " + std::to_string(msg.data().size()) + " bytes, height * step needs " +
                     std::to_string(static_cast<std::size_t>(msg.step()) * msg.height()));
  }
  if (msg.is_bigendian() && CV_ELEM_SIZE1(type) > 1) throw ImageError("big-endian multi-byte images are not supported");
  return cv::Mat(static_cast<int>(msg.height()), static_cast<int>(msg.width()), type,
                 const_cast<std::uint8_t*>(msg.data().data()), msg.step());
}

cv::Mat to_mono8(const sensor_msgs::msg::Image& msg) {
  const cv::Mat v = view(msg);
  const std::string& e = msg.encoding();
  if (e == "mono8" || e == "8UC1") return v;
  cv::Mat gray;
  if (e == "bgr8") {
    cv::cvtColor(v, gray, cv::COLOR_BGR2GRAY);
  } else if (e == "rgb8") {
    cv::cvtColor(v, gray, cv::COLOR_RGB2GRAY);
  } else if (e == "bgra8") {
    cv::cvtColor(v, gray, cv::COLOR_BGRA2GRAY);
  } else if (e == "rgba8") {
    cv::cvtColor(v, gray, cv::COLOR_RGBA2GRAY);
  } else {
    throw ImageError("cannot convert image encoding '" + e + "' to mono8 (expected mono8, bgr8, rgb8, bgra8 or rgba8)");
  }
  return gray;
}

}  // namespace mpar::conv
