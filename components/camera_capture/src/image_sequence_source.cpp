// SPDX-License-Identifier: Apache-2.0
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "mpar/camera_capture/frame_source.hpp"

namespace mpar::camera_capture {

namespace {

int imread_flags(const std::string& encoding) {
  // Decode straight to the published layout: no second conversion per frame.
  return encoding == "mono8" ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR;
}

std::string size_text(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

ImageSequenceSource::ImageSequenceSource(const std::string& path, const std::string& encoding, double rate_hz,
                                         bool loop)
    : path_(path), encoding_(encoding), rate_hz_(rate_hz), loop_(loop) {
  if (encoding_ != "bgr8" && encoding_ != "mono8") {
    throw std::invalid_argument("image sequence '" + path + "': encoding '" + encoding + "' must be bgr8 or mono8");
  }
  if (!std::isfinite(rate_hz_) || rate_hz_ < 0.0) {
    throw std::invalid_argument("image sequence '" + path + "': rate_hz must be >= 0");
  }
  files_ = list_image_sequence(path);
  // The size of the sequence is that of its first readable file; later unreadable files are
  // per-frame errors, but a sequence with none readable cannot be played at all.
  for (const auto& f : files_) {
    const cv::Mat first = cv::imread(f, imread_flags(encoding_));
    if (!first.empty()) {
      size_ = first.size();
      return;
    }
  }
  throw std::runtime_error("image sequence '" + path + "': none of its " + std::to_string(files_.size()) +
                           " files can be decoded as an image");
}

Frame ImageSequenceSource::read() {
  Frame frame;
  if (next_ >= files_.size()) {
    if (!loop_) {
      frame.end = true;
      frame.outcome = Outcome::failure(Code::insufficient_data, "end of image sequence " + path_);
      return frame;
    }
    next_ = 0;
  }
  const std::string& file = files_[next_++];
  frame.origin = file;
  cv::Mat image;
  try {
    image = cv::imread(file, imread_flags(encoding_));
  } catch (const cv::Exception& e) {
    // imread throws for some corrupt files instead of returning an empty Mat.
    frame.outcome = Outcome::failure(Code::invalid_input, "cannot decode " + file + ": " + e.what());
    return frame;
  }
  if (image.empty()) {
    frame.outcome = Outcome::failure(Code::invalid_input, "cannot read or decode " + file);
    return frame;
  }
  if (image.size() != size_) {
    frame.outcome = Outcome::failure(Code::invalid_input,
                                     file + " is " + size_text(image.size()) + ", the sequence is " + size_text(size_));
    return frame;
  }
  frame.image = std::move(image);
  return frame;
}

std::string ImageSequenceSource::description() const {
  std::ostringstream s;
  s << "image sequence " << path_ << " (" << files_.size() << " files, " << size_text(size_) << ", " << encoding_
    << ", ";
  if (rate_hz_ > 0.0)
    s << rate_hz_ << " Hz";
  else
    s << "unpaced";
  s << (loop_ ? ", loop)" : ")");
  return s.str();
}

}  // namespace mpar::camera_capture
