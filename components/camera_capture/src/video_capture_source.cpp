// SPDX-License-Identifier: Apache-2.0
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <opencv2/videoio.hpp>

#include "mpar/camera_capture/frame_source.hpp"

namespace mpar::camera_capture {

namespace {

std::string size_text(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (unsigned char c : s) {
    if (!std::isdigit(c)) return false;
  }
  return true;
}

cv::Size reported_size(cv::VideoCapture& cap) {
  return {static_cast<int>(std::lround(cap.get(cv::CAP_PROP_FRAME_WIDTH))),
          static_cast<int>(std::lround(cap.get(cv::CAP_PROP_FRAME_HEIGHT)))};
}

}  // namespace

struct VideoCaptureSource::Impl {
  cv::VideoCapture cap;
  std::string name;  // device or path, for messages
};

VideoCaptureSource::VideoCaptureSource() : impl_(std::make_unique<Impl>()) {}
VideoCaptureSource::~VideoCaptureSource() = default;

std::unique_ptr<VideoCaptureSource> VideoCaptureSource::open_device(const std::string& device, cv::Size size,
                                                                    double fps, const std::string& fourcc,
                                                                    const std::string& encoding) {
  if (encoding != "bgr8" && encoding != "mono8") {
    throw std::invalid_argument("V4L2 device '" + device + "': encoding '" + encoding + "' must be bgr8 or mono8");
  }
  if (!fourcc.empty() && fourcc.size() != 4) {
    throw std::invalid_argument("V4L2 device '" + device + "': fourcc '" + fourcc + "' must be 4 characters");
  }
  const bool by_index = all_digits(device);
  const std::string node = by_index ? "/dev/video" + device : device;
  std::error_code ec;
  // Checked first because OpenCV only logs a warning and returns "not opened" for a missing node.
  if (!std::filesystem::exists(node, ec)) {
    throw std::runtime_error("V4L2 device '" + device + "': " + node + " does not exist (is the camera plugged in?)");
  }
  std::unique_ptr<VideoCaptureSource> s(new VideoCaptureSource());
  s->impl_->name = device;
  s->encoding_ = encoding;
  auto& cap = s->impl_->cap;
  const bool opened = by_index ? cap.open(std::stoi(device), cv::CAP_V4L2) : cap.open(device, cv::CAP_V4L2);
  if (!opened || !cap.isOpened()) {
    throw std::runtime_error("V4L2 device '" + device +
                             "' cannot be opened (permissions? in use? not a capture device?)");
  }
  // Format before size before rate: drivers offer sizes per format and rates per size.
  if (!fourcc.empty())
    cap.set(cv::CAP_PROP_FOURCC, cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]));
  if (size.width > 0 && size.height > 0) {
    cap.set(cv::CAP_PROP_FRAME_WIDTH, size.width);
    cap.set(cv::CAP_PROP_FRAME_HEIGHT, size.height);
  }
  if (fps > 0.0) cap.set(cv::CAP_PROP_FPS, fps);
  // Drivers silently pick the nearest mode they support: report what we really got.
  s->size_ = reported_size(cap);
  if (s->size_.width <= 0 || s->size_.height <= 0) {
    throw std::runtime_error("V4L2 device '" + device + "' reports no frame size");
  }
  if (size.width > 0 && s->size_ != size) {
    throw std::runtime_error("V4L2 device '" + device + "' does not offer " + size_text(size) + " (the driver chose " +
                             size_text(s->size_) + ")");
  }
  std::ostringstream d;
  d << "V4L2 device " << device << " (" << size_text(s->size_) << ", " << cap.get(cv::CAP_PROP_FPS) << " fps, "
    << encoding << ")";
  s->description_ = d.str();
  return s;
}

std::unique_ptr<VideoCaptureSource> VideoCaptureSource::open_file(const std::string& path, const std::string& encoding,
                                                                  double rate_hz, bool loop) {
  if (encoding != "bgr8" && encoding != "mono8") {
    throw std::invalid_argument("video file '" + path + "': encoding '" + encoding + "' must be bgr8 or mono8");
  }
  if (!std::isfinite(rate_hz) || rate_hz < 0.0)
    throw std::invalid_argument("video file '" + path + "': rate_hz must be >= 0");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error("video file '" + path + "' does not exist");
  std::unique_ptr<VideoCaptureSource> s(new VideoCaptureSource());
  s->impl_->name = path;
  s->encoding_ = encoding;
  s->rate_hz_ = rate_hz;
  s->loop_ = loop;
  s->is_file_ = true;
  auto& cap = s->impl_->cap;
  if (!cap.open(path, cv::CAP_ANY) || !cap.isOpened()) {
    throw std::runtime_error("video file '" + path + "' cannot be opened (no OpenCV backend decodes it)");
  }
  s->size_ = reported_size(cap);
  if (s->size_.width <= 0 || s->size_.height <= 0) {
    // Some containers only know the size once a frame is decoded.
    cv::Mat first;
    if (!cap.read(first) || first.empty()) throw std::runtime_error("video file '" + path + "' has no decodable frame");
    s->size_ = first.size();
    cap.set(cv::CAP_PROP_POS_FRAMES, 0);
  }
  std::ostringstream d;
  d << "video file " << path << " (" << size_text(s->size_) << ", " << encoding << ", ";
  if (rate_hz > 0.0)
    d << rate_hz << " Hz";
  else
    d << "unpaced";
  d << (loop ? ", loop)" : ")");
  s->description_ = d.str();
  return s;
}

Frame VideoCaptureSource::read() {
  Frame frame;
  frame.origin = impl_->name + " frame " + std::to_string(frame_index_);
  cv::Mat raw;
  bool got = false;
  try {
    got = impl_->cap.read(raw) && !raw.empty();
    if (!got && is_file_) {
      if (!loop_) {
        frame.end = true;
        frame.outcome = Outcome::failure(Code::insufficient_data, "end of " + impl_->name);
        return frame;
      }
      impl_->cap.set(cv::CAP_PROP_POS_FRAMES, 0);
      got = impl_->cap.read(raw) && !raw.empty();
    }
  } catch (const cv::Exception& e) {
    frame.outcome = Outcome::failure(Code::internal_error, impl_->name + ": " + e.what());
    return frame;
  }
  ++frame_index_;
  if (!got) {
    frame.outcome = Outcome::failure(Code::internal_error,
                                     is_file_ ? impl_->name + ": no frame after rewinding (file unreadable?)"
                                              : impl_->name + ": no frame from the device (timeout, or unplugged?)");
    return frame;
  }
  if (raw.size() != size_) {
    frame.outcome = Outcome::failure(Code::invalid_input,
                                     frame.origin + " is " + size_text(raw.size()) + ", expected " + size_text(size_));
    return frame;
  }
  try {
    frame.image = convert_to_encoding(raw, encoding_);
  } catch (const std::exception& e) {
    frame.outcome = Outcome::failure(Code::invalid_input, frame.origin + ": " + e.what());
    return frame;
  }
  return frame;
}

}  // namespace mpar::camera_capture
