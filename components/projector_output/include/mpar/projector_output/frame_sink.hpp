#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mpar::projector_output {

/// Where projector frames go: a display (the real projector is one), files, or nowhere.
struct SinkSettings {
  std::string sink = "null";        ///< null | file | window
  std::string output_dir = "projector_frames";  ///< file: PNG files <output_dir>/frame_<n>.png
  int file_every_n = 1;             ///< file: write every n-th frame (>= 1)
  int max_files = 0;                ///< file: stop writing after this many (0 = no limit)
  std::string window_name = "mpar projector";
  int screen_x = 0;                 ///< window: top-left of the projector's screen in the desktop
  int screen_y = 0;
  bool fullscreen = true;
  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projector_output") const;
};

/// Frame timing seen by the sink.
struct SinkStats {
  std::uint64_t frames = 0;
  std::uint64_t written = 0;
  double mean_interval_ms = 0.0;
  double max_interval_ms = 0.0;
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Shows or stores one bgr8 frame. Returns false (with `error`) on I/O failure.
  virtual bool show(const cv::Mat& bgr, std::uint64_t index, std::string& error) = 0;
};

/// Throws std::invalid_argument for invalid settings, std::runtime_error if the sink cannot be
/// opened (unwritable directory, no display).
std::unique_ptr<FrameSink> make_sink(const SinkSettings& settings);

}  // namespace mpar::projector_output
