// SPDX-License-Identifier: Apache-2.0
#include "test_support.hpp"

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace mpar::camera_capture::test {

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "mpar_capture_XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

cv::Mat numbered_frame(int index, int w, int h) { return cv::Mat(h, w, CV_8UC3, cv::Scalar(index, 255 - index, 7)); }

int frame_index(const cv::Mat& image) {
  if (image.channels() == 3) return image.at<cv::Vec3b>(0, 0)[0];
  throw std::invalid_argument("frame_index needs a bgr8 image");
}

void write_numbered_png(const std::string& path, int index, int w, int h) {
  if (!cv::imwrite(path, numbered_frame(index, w, h))) throw std::runtime_error("cannot write " + path);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string camera_info_yaml(int w, int h) {
  const std::string fx = std::to_string(0.9 * w), cx = std::to_string(0.5 * w - 0.5),
                    cy = std::to_string(0.5 * h - 0.5);
  return "image_width: " + std::to_string(w) + "\nimage_height: " + std::to_string(h) +
         "\ncamera_name: test_camera\n"
         "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [" +
         fx + ", 0.0, " + cx + ", 0.0, " + fx + ", " + cy +
         ", 0.0, 0.0, 1.0]\n"
         "distortion_model: plumb_bob\n"
         "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [-0.1, 0.02, 0.001, -0.002, 0.0]\n"
         "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]\n"
         "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" +
         fx + ", 0.0, " + cx + ", 0.0, 0.0, " + fx + ", " + cy + ", 0.0, 0.0, 0.0, 1.0, 0.0]\n";
}

}  // namespace mpar::camera_capture::test
