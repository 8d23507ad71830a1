// SPDX-License-Identifier: Apache-2.0
#include "mpar/conversions/point_cloud.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace mpar::conv {

namespace {
constexpr std::uint8_t kFloat32 = 7;  // sensor_msgs/PointField FLOAT32
}

std::unique_ptr<sensor_msgs::msg::PointCloud2> to_cloud_msg(const cv::Mat& xyz) {
  if (xyz.type() != CV_32FC3) throw std::invalid_argument("to_cloud_msg: expected a CV_32FC3 Mat of points");
  auto msg = std::make_unique<sensor_msgs::msg::PointCloud2>();
  msg->height(static_cast<std::uint32_t>(xyz.rows));
  msg->width(static_cast<std::uint32_t>(xyz.cols));
  const char* names[] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    sensor_msgs::msg::PointField f;
    f.name(names[i]);
    f.offset(4 * i);
    f.datatype(kFloat32);
    f.count(1);
    msg->fields().push_back(f);
  }
  msg->is_bigendian(false);
  msg->point_step(12);
  msg->row_step(12 * static_cast<std::uint32_t>(xyz.cols));
  msg->data().resize(static_cast<std::size_t>(msg->row_step()) * static_cast<std::size_t>(xyz.rows));
  bool dense = true;
  for (int r = 0; r < xyz.rows; ++r) {
    const auto* p = xyz.ptr<cv::Vec3f>(r);
    std::memcpy(msg->data().data() + static_cast<std::size_t>(msg->row_step()) * r, p, msg->row_step());
    for (int c = 0; c < xyz.cols && dense; ++c)
      dense = std::isfinite(p[c][0]) && std::isfinite(p[c][1]) && std::isfinite(p[c][2]);
  }
  msg->is_dense(dense);
  return msg;
}

cv::Mat from_cloud_msg(const sensor_msgs::msg::PointCloud2& msg) {
  int offsets[3] = {-1, -1, -1};
  for (const auto& f : msg.fields()) {
    const int i = f.name() == "x" ? 0 : f.name() == "y" ? 1 : f.name() == "z" ? 2 : -1;
    if (i < 0) continue;
    if (f.datatype() != kFloat32 || f.count() != 1) {
      throw std::invalid_argument("PointCloud2 field '" + f.name() + "' must be one float32");
    }
    offsets[i] = static_cast<int>(f.offset());
  }
  for (int i = 0; i < 3; ++i) {
    if (offsets[i] < 0) throw std::invalid_argument(std::string("PointCloud2 has no float32 field '") + "xyz"[i] + "'");
    if (static_cast<std::uint32_t>(offsets[i]) + 4 > msg.point_step())
      throw std::invalid_argument("PointCloud2 field offset beyond point_step");
  }
  if (msg.is_bigendian()) throw std::invalid_argument("big-endian PointCloud2 is not supported");
  if (msg.width() == 0 || msg.height() == 0) throw std::invalid_argument("PointCloud2 is empty");
  if (msg.row_step() < msg.width() * msg.point_step() ||
      msg.data().size() < static_cast<std::size_t>(msg.row_step()) * msg.height()) {
    throw std::invalid_argument("PointCloud2 data is shorter than height * row_step");
  }
  cv::Mat out(static_cast<int>(msg.height()), static_cast<int>(msg.width()), CV_32FC3);
  for (std::uint32_t r = 0; r < msg.height(); ++r) {
    const std::uint8_t* row = msg.data().data() + static_cast<std::size_t>(msg.row_step()) * r;
    auto* o = out.ptr<cv::Vec3f>(static_cast<int>(r));
    for (std::uint32_t c = 0; c < msg.width(); ++c) {
      for (int i = 0; i < 3; ++i) std::memcpy(&o[c][i], row + c * msg.point_step() + offsets[i], 4);
    }
  }
  return out;
}

}  // namespace mpar::conv
