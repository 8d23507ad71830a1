#include "mpar/camera_capture/capture_settings.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mpar::camera_capture {

std::vector<std::string> CaptureSettings::violations() const {
  std::vector<std::string> v;
  const bool is_device = source == "v4l2";
  const bool is_file = source == "video" || source == "images";
  if (!is_device && !is_file) v.push_back("source '" + source + "' must be one of v4l2, video, images");
  if (encoding != "bgr8" && encoding != "mono8") v.push_back("encoding '" + encoding + "' must be bgr8 or mono8");
  if (is_device && device.empty()) v.push_back("device must name a V4L2 device (/dev/videoN or an index) for source v4l2");
  if (is_file && path.empty()) v.push_back("path must name a video file, image directory or glob for source " + source);
  if (width_px < 0 || height_px < 0) {
    v.push_back("width_px and height_px must be >= 0 (got " + std::to_string(width_px) + "x" + std::to_string(height_px) + ")");
  } else if ((width_px == 0) != (height_px == 0)) {
    // A half-given resolution would leave the other half to the driver: almost never intended.
    v.push_back("width_px and height_px must both be 0 (camera_info resolution) or both be set (got " +
                std::to_string(width_px) + "x" + std::to_string(height_px) + ")");
  }
  if (!std::isfinite(fps) || fps < 0.0 || fps > 1000.0) v.push_back("fps must be in [0, 1000] (0: device default)");
  if (!fourcc.empty() && fourcc.size() != 4) v.push_back("fourcc '" + fourcc + "' must be empty or 4 characters");
  if (!std::isfinite(rate_hz) || rate_hz < 0.0 || rate_hz > 10000.0) {
    v.push_back("rate_hz must be in [0, 10000] (0: unpaced)");
  }
  if (camera_info_file.empty()) v.push_back("camera_info_file must name the camera's calibration (ROS camera_info YAML)");
  if (frame_id.empty()) v.push_back("frame_id must not be empty");
  return v;
}

void CaptureSettings::validate(const std::string& source_name) const {
  const auto v = violations();
  if (v.empty()) return;
  std::ostringstream s;
  s << source_name << ": invalid capture settings:";
  for (const auto& m : v) s << "\n  - " << m;
  throw std::invalid_argument(s.str());
}

}  // namespace mpar::camera_capture
