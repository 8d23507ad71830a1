// SPDX-License-Identifier: Apache-2.0
#include "mpar/camera_capture/frame_source.hpp"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace mpar::camera_capture {

namespace fs = std::filesystem;

namespace {

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

bool is_glob(const std::string& path) { return path.find_first_of("*?[") != std::string::npos; }

}  // namespace

cv::Mat convert_to_encoding(const cv::Mat& image, const std::string& encoding) {
  if (encoding != "bgr8" && encoding != "mono8") {
    throw std::invalid_argument("encoding '" + encoding + "' must be bgr8 or mono8");
  }
  cv::Mat eight = image;
  if (image.depth() == CV_16U) {
    image.convertTo(eight, CV_8U, 1.0 / 257.0);  // full 16-bit range onto full 8-bit range
  } else if (image.depth() != CV_8U) {
    throw std::invalid_argument("frame depth must be 8 or 16 bit unsigned (OpenCV depth " +
                                std::to_string(image.depth()) + ")");
  }
  const int channels = eight.channels();
  cv::Mat out;
  if (encoding == "bgr8") {
    if (channels == 3) return eight;
    if (channels == 1)
      cv::cvtColor(eight, out, cv::COLOR_GRAY2BGR);
    else if (channels == 4)
      cv::cvtColor(eight, out, cv::COLOR_BGRA2BGR);
  } else {
    if (channels == 1) return eight;
    if (channels == 3)
      cv::cvtColor(eight, out, cv::COLOR_BGR2GRAY);
    else if (channels == 4)
      cv::cvtColor(eight, out, cv::COLOR_BGRA2GRAY);
  }
  if (out.empty())
    throw std::invalid_argument("frame has " + std::to_string(channels) + " channels; expected 1, 3 or 4");
  return out;
}

std::vector<std::string> list_image_sequence(const std::string& path) {
  std::vector<std::string> files;
  if (is_glob(path)) {
    glob_t g{};
    const int rc = ::glob(path.c_str(), 0, nullptr, &g);
    if (rc == 0) {
      for (std::size_t i = 0; i < g.gl_pathc; ++i) {
        if (fs::is_regular_file(g.gl_pathv[i])) files.emplace_back(g.gl_pathv[i]);
      }
    }
    globfree(&g);
    if (files.empty()) throw std::runtime_error("image sequence '" + path + "': the pattern matches no files");
  } else {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw std::runtime_error("image sequence directory '" + path + "' does not exist");
    if (!fs::is_directory(path, ec)) {
      throw std::runtime_error("image sequence '" + path + "' is not a directory (give a directory or a glob pattern)");
    }
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      if (entry.is_regular_file() && is_image_file(entry.path())) files.push_back(entry.path().string());
    }
    if (ec) throw std::runtime_error("image sequence directory '" + path + "' cannot be listed: " + ec.message());
    if (files.empty()) throw std::runtime_error("image sequence directory '" + path + "' has no PNG or JPG files");
  }
  // Directory order is arbitrary; recordings are named so that sorting gives capture order.
  std::sort(files.begin(), files.end());
  return files;
}

std::unique_ptr<FrameSource> make_frame_source(const CaptureSettings& settings, cv::Size default_size) {
  if (settings.source == "images") {
    return std::make_unique<ImageSequenceSource>(settings.path, settings.encoding, settings.rate_hz, settings.loop);
  }
  if (settings.source == "video") {
    return VideoCaptureSource::open_file(settings.path, settings.encoding, settings.rate_hz, settings.loop);
  }
  if (settings.source == "v4l2") {
    const cv::Size size = settings.width_px > 0 ? cv::Size(settings.width_px, settings.height_px) : default_size;
    return VideoCaptureSource::open_device(settings.device, size, settings.fps, settings.fourcc, settings.encoding);
  }
  throw std::invalid_argument("source '" + settings.source + "' must be one of v4l2, video, images");
}

}  // namespace mpar::camera_capture
