// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <mpar/params/param_table.hpp>

namespace mpar::camera_capture {

/// What the capture reads and how it publishes it: the node's parameters (capture_parameters()
/// has their rules; rate_hz may change while the capture runs).
struct CaptureSettings {
  /// "v4l2" (a camera through OpenCV's V4L2 backend), "video" (a video file) or "images" (an
  /// image sequence: a directory of PNG/JPG files, or a glob pattern, in sorted file-name order).
  std::string source = "v4l2";
  /// V4L2 device: a path such as "/dev/video0" or a device index such as "0".
  std::string device = "/dev/video0";
  /// Video file, image directory or glob pattern (sources "video" and "images").
  std::string path;
  /// Requested V4L2 resolution in pixels; 0 and 0: the camera_info's resolution.
  int width_px = 0;
  int height_px = 0;
  /// Requested V4L2 frame rate in Hz; 0: the device's default.
  double fps = 30.0;
  /// Requested V4L2 pixel format as a FOURCC such as "MJPG" or "YUYV"; empty: the device's default.
  std::string fourcc;
  /// Playback rate of video files and image sequences in Hz; 0: as fast as frames can be read.
  double rate_hz = 30.0;
  /// Restart a video file or image sequence at its end instead of stopping.
  bool loop = false;
  /// Published encoding: "bgr8" or "mono8".
  std::string encoding = "bgr8";
  /// ROS camera_info YAML with the calibration of this camera (required).
  std::string camera_info_file;
  /// header.frame_id of both topics.
  std::string frame_id = "camera_optical_frame";

  /// Every rule the settings break (the table's and the cross-field ones), one message each,
  /// each starting with the parameter's name; empty when valid.
  std::vector<std::string> violations() const;
  /// Throws std::invalid_argument listing every violation, prefixed by `source_name` (the node or
  /// file the settings came from).
  void validate(const std::string& source_name = "camera_capture") const;
};

/// The parameter table of CaptureSettings: the node's parameters, violations() and the README.
const params::Table<CaptureSettings>& capture_parameters();

/// The node's own settings besides what it captures (capture_node_parameters() has the rules).
struct CaptureNodeSettings {
  double report_period_s = 5.0;  ///< statistics log period, s; 0 = off
  /// Throws std::invalid_argument listing every violation, prefixed by `source_name`.
  void validate(const std::string& source_name = "camera_capture") const;
};

/// The parameter table of CaptureNodeSettings.
const params::Table<CaptureNodeSettings>& capture_node_parameters();

}  // namespace mpar::camera_capture
