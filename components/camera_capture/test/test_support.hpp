// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace mpar::camera_capture::test {

/// A fresh directory under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// A w x h bgr8 frame whose every pixel encodes `index` (B = index, G = 255 - index, R = 7), so a
/// test can tell frames apart after a round trip through PNG.
cv::Mat numbered_frame(int index, int w, int h);
/// The index numbered_frame() encoded, read from pixel (0, 0) of a bgr8 or mono8 image.
int frame_index(const cv::Mat& image);
/// Writes numbered_frame(index, w, h) as a PNG; fails the test (throws) if it cannot.
void write_numbered_png(const std::string& path, int index, int w, int h);
/// Writes a text file.
void write_text(const std::string& path, const std::string& text);
/// A valid ROS camera_info YAML for a w x h camera with plumb_bob distortion.
std::string camera_info_yaml(int w, int h);

}  // namespace mpar::camera_capture::test
