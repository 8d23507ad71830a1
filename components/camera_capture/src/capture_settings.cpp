// SPDX-License-Identifier: Apache-2.0
#include "mpar/camera_capture/capture_settings.hpp"

#include <cmath>
#include <stdexcept>

namespace mpar::camera_capture {

const params::Table<CaptureSettings>& capture_parameters() {
  using S = CaptureSettings;
  static const params::Table<S> table = {
      params::field("source", &S::source, "", "where frames come from: a V4L2 camera, a video file, an image sequence")
          .one_of({"v4l2", "video", "images"}),
      params::field("device", &S::device, "", "v4l2: device path or index (\"0\"; quote it in YAML)"),
      params::field("path", &S::path, "",
                    "video / images: video file, image directory or glob; relative: the share directory"),
      params::field("width_px", &S::width_px, "px", "v4l2: requested width; 0 (with height_px 0): the camera_info's")
          .range(0, 16384),
      params::field("height_px", &S::height_px, "px", "v4l2: requested height; 0 (with width_px 0): the camera_info's")
          .range(0, 16384),
      params::field("fps", &S::fps, "Hz", "v4l2: requested frame rate; 0: the driver's default").range(0.0, 1000.0),
      params::field("fourcc", &S::fourcc, "", "v4l2: pixel format (MJPG, YUYV, ...); empty: the driver's default"),
      params::field("rate_hz", &S::rate_hz, "Hz",
                    "video / images: playback rate; 0: as fast as frames decode; changes from the next frame")
          .range(0.0, 10000.0)
          .live(),
      params::field("loop", &S::loop, "", "video / images: restart at the end (else the capture stops there)"),
      params::field("encoding", &S::encoding, "", "published encoding").one_of({"bgr8", "mono8"}),
      params::field("camera_info_file", &S::camera_info_file, "",
                    "required: ROS camera_info YAML of this camera; relative: the share directory"),
      params::field("frame_id", &S::frame_id, "", "header.frame_id of both topics"),
  };
  return table;
}

std::vector<std::string> CaptureSettings::violations() const {
  std::vector<std::string> v = params::violations(capture_parameters(), *this);
  const bool is_device = source == "v4l2";
  const bool is_file = source == "video" || source == "images";
  if (is_device && device.empty())
    v.push_back("device = \"\": must name a V4L2 device (/dev/videoN or an index) for source v4l2");
  if (is_file && path.empty()) {
    v.push_back("path = \"\": must name a video file, image directory or glob for source " + source);
  }
  if (width_px >= 0 && height_px >= 0 && (width_px == 0) != (height_px == 0)) {
    // A half-given resolution would leave the other half to the driver: almost never intended.
    v.push_back("width_px and height_px = " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                ": must both be 0 (camera_info resolution) or both be set");
  }
  if (!fourcc.empty() && fourcc.size() != 4) v.push_back("fourcc = \"" + fourcc + "\": must be empty or 4 characters");
  if (camera_info_file.empty()) {
    v.push_back("camera_info_file = \"\": must name the camera's calibration (ROS camera_info YAML)");
  }
  if (frame_id.empty()) v.push_back("frame_id = \"\": must not be empty");
  return v;
}

void CaptureSettings::validate(const std::string& source_name) const {
  params::throw_if_any(source_name, violations());
}

const params::Table<CaptureNodeSettings>& capture_node_parameters() {
  using S = CaptureNodeSettings;
  static const params::Table<S> table = {
      params::field("report_period_s", &S::report_period_s, "s",
                    "period of the statistics log line (frames, fps, read and publish time); 0 = off")
          .range(0.0, 3600.0)
          .live(),
  };
  return table;
}

void CaptureNodeSettings::validate(const std::string& source_name) const {
  params::throw_if_any(source_name, params::violations(capture_node_parameters(), *this));
}

}  // namespace mpar::camera_capture
