#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mpar::apriltag {

/// Tuning of libapriltag. Defaults suit noisy 720p/1080p frames (DESIGN §10).
struct DetectorSettings {
  std::string family = "tag36h11";  ///< tag36h11 | tag25h9 | tag16h5 | tagStandard41h12
  double quad_decimate = 2.0;       ///< >= 1; quad search on a decimated image
  int nthreads = 1;                 ///< 1..64
  double quad_sigma_px = 0.8;       ///< Gaussian blur sigma for quad search, 0 = off
  bool refine_edges = true;
  int max_hamming = 2;              ///< bits corrected, 0..3 (3 costs a large decode table)
  double decode_sharpening = 0.25;  ///< >= 0
  double min_decision_margin = 0.0; ///< detections below are dropped, >= 0

  /// Throws std::invalid_argument listing every violation, prefixed by `source` (file or node).
  void validate(const std::string& source = "") const;
};

/// True for the families this wrapper can create.
bool is_supported_family(const std::string& family);
std::vector<std::string> supported_families();

/// One decoded tag. Pixel coordinates use OpenCV's convention (integer = pixel centre).
struct Detection {
  std::string family;
  int id = -1;
  int hamming = 0;
  double decision_margin = 0.0;
  /// libapriltag 3 no longer computes goodness; kept 0 for apriltag_msgs compatibility.
  double goodness = 0.0;
  cv::Point2d centre_px;
  /// Tag-frame order: bottom-left, bottom-right, top-right, top-left (counter-clockwise in the
  /// tag frame with y up).
  std::array<cv::Point2d, 4> corners_px;
  /// Maps tag coordinates in [-1,1]^2 (x right, y down as printed) to OpenCV pixels.
  cv::Matx33d homography;
};

/// Per-frame outcome: a bad frame gives ok = false and a reason instead of throwing.
struct DetectResult {
  bool ok = false;
  std::string error;
  std::vector<Detection> detections;
};

/// The offset that converts libapriltag pixel coordinates to OpenCV's (verified by test).
inline constexpr double kApriltagToOpenCvOffsetPx = -0.5;

/// Owns a libapriltag detector and family. Not thread-safe: use one per thread.
class Detector {
 public:
  explicit Detector(DetectorSettings settings);
  ~Detector();
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  /// `encoding` as in sensor_msgs/Image: "mono8", "bgr8" or "rgb8".
  DetectResult detect(const cv::Mat& image, const std::string& encoding);

  const DetectorSettings& settings() const { return settings_; }

 private:
  struct Impl;
  DetectorSettings settings_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpar::apriltag
