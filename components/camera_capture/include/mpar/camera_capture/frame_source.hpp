// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <mpar/outcome/outcome.hpp>

#include "mpar/camera_capture/capture_settings.hpp"

namespace mpar::camera_capture {

/// One read from a FrameSource.
struct Frame {
  /// ok: `image` holds the next frame. Otherwise this frame failed and the next read may succeed:
  /// invalid_input (a file that does not decode, a frame of another size or a layout that cannot
  /// be converted), internal_error (the device or decoder failed or timed out).
  Outcome outcome;
  /// A video file or image sequence without `loop` has no more frames (`outcome` is then
  /// insufficient_data); the source stays at its end.
  bool end = false;
  /// 8-bit BGR (CV_8UC3) or 8-bit grey (CV_8UC1), as the source's encoding says.
  cv::Mat image;
  /// Where the frame came from (file name, or "frame N" of a device or video), for messages.
  std::string origin;
};

/// A source of camera frames. Opening errors throw (the constructor or factory names the device
/// or path); per-frame problems come back as a status, never as an exception, so that one bad
/// frame does not stop a capture loop.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Blocks until the next frame (a device's next exposure; a file source returns at once).
  virtual Frame read() = 0;
  /// Size every frame has; frames of another size come back as kError.
  virtual cv::Size frame_size() const = 0;
  /// "bgr8" or "mono8".
  virtual const std::string& encoding() const = 0;
  /// Rate at which the caller should pace reads in Hz; 0: do not pace (a device paces itself).
  virtual double playback_rate_hz() const = 0;
  /// For logs: backend, device or path, size, rate.
  virtual std::string description() const = 0;
};

/// Converts `image` (8- or 16-bit, 1, 3 or 4 channels) to 8-bit `encoding` ("bgr8"/"mono8").
/// Throws std::invalid_argument for other depths or channel counts or encodings.
cv::Mat convert_to_encoding(const cv::Mat& image, const std::string& encoding);

/// Files of an image sequence, sorted by file name (by path for a glob): every *.png, *.jpg and
/// *.jpeg (any case) of a directory, or the matches of a glob pattern. Throws std::runtime_error
/// naming `path` if the directory does not exist or nothing matches.
std::vector<std::string> list_image_sequence(const std::string& path);

/// Plays an image sequence (see list_image_sequence). The frame size is that of the first
/// readable file; a file that cannot be decoded or has another size is a kError frame and the
/// next read goes on with the next file.
class ImageSequenceSource : public FrameSource {
 public:
  /// Throws std::runtime_error naming `path` for a missing directory, no images, or no readable
  /// image; std::invalid_argument for a bad encoding or negative rate.
  ImageSequenceSource(const std::string& path, const std::string& encoding, double rate_hz, bool loop);
  Frame read() override;
  cv::Size frame_size() const override { return size_; }
  const std::string& encoding() const override { return encoding_; }
  double playback_rate_hz() const override { return rate_hz_; }
  std::string description() const override;
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::string path_;
  std::string encoding_;
  double rate_hz_;
  bool loop_;
  std::vector<std::string> files_;
  std::size_t next_ = 0;
  cv::Size size_;
};

/// A camera (OpenCV VideoCapture, V4L2 backend) or a video file (any backend OpenCV has).
class VideoCaptureSource : public FrameSource {
 public:
  /// Opens V4L2 `device` ("/dev/videoN" or an index) and asks for `size` (0x0: the driver's
  /// default), `fps` (0: default) and `fourcc` (empty: default). Throws std::runtime_error naming
  /// the device if it does not exist or cannot be opened.
  static std::unique_ptr<VideoCaptureSource> open_device(const std::string& device, cv::Size size, double fps,
                                                         const std::string& fourcc, const std::string& encoding);
  /// Opens video file `path`, played at `rate_hz` (0: unpaced). Throws std::runtime_error naming
  /// the path if it does not exist or cannot be decoded.
  static std::unique_ptr<VideoCaptureSource> open_file(const std::string& path, const std::string& encoding,
                                                       double rate_hz, bool loop);
  ~VideoCaptureSource() override;

  Frame read() override;
  cv::Size frame_size() const override { return size_; }
  const std::string& encoding() const override { return encoding_; }
  double playback_rate_hz() const override { return rate_hz_; }
  std::string description() const override { return description_; }

 private:
  VideoCaptureSource();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string encoding_;
  double rate_hz_ = 0.0;
  bool loop_ = false;
  bool is_file_ = false;
  cv::Size size_;
  std::string description_;
  std::uint64_t frame_index_ = 0;
};

/// The source `settings` ask for. For "v4l2" without an explicit resolution, `default_size`
/// (the camera_info's) is requested. Throws as the sources' constructors do.
std::unique_ptr<FrameSource> make_frame_source(const CaptureSettings& settings, cv::Size default_size);

}  // namespace mpar::camera_capture
