// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <mpar/outcome/outcome.hpp>
#include <mpar/params/param_table.hpp>

namespace mpar::projector_output {

/// Where projector frames go: a display (the real projector is one), files, or nowhere.
/// sink_parameters() has the rules; file_every_n and max_files may change between frames.
struct SinkSettings {
  std::string sink = "null";                    ///< null | file | window
  std::string output_dir = "projector_frames";  ///< file: PNG files <output_dir>/frame_<n>.png
  int file_every_n = 1;                         ///< file: write every n-th frame (>= 1)
  int max_files = 0;                            ///< file: stop writing after this many (0 = no limit)
  std::string window_name = "mpar projector";
  int screen_x = 0;  ///< window: top-left of the projector's screen in the desktop
  int screen_y = 0;
  bool fullscreen = true;
  /// Throws std::invalid_argument listing every violation (table rules and cross-field rules),
  /// prefixed by `source`.
  void validate(const std::string& source = "projector_output") const;
};

/// The parameter table of SinkSettings: the node's parameters, validate() and the README table.
const params::Table<SinkSettings>& sink_parameters();

/// The node's own settings besides the sink's (output_node_parameters() has the rules).
struct OutputNodeSettings {
  double report_period_s = 5.0;  ///< frame-timing log period, s; 0 = off
  /// Throws std::invalid_argument listing every violation, prefixed by `source`.
  void validate(const std::string& source = "projector_output") const;
};

/// The parameter table of OutputNodeSettings.
const params::Table<OutputNodeSettings>& output_node_parameters();

/// Frame timing seen by the sink.
struct SinkStats {
  std::uint64_t frames = 0;
  std::uint64_t written = 0;
  double mean_interval_ms = 0.0;
  double max_interval_ms = 0.0;
};

/// A sink. Not thread-safe: show() and update_live_settings() must not run at the same time.
class FrameSink {
 public:
  explicit FrameSink(const SinkSettings& settings) : settings_(settings) {}
  virtual ~FrameSink() = default;
  /// Shows or stores one bgr8 frame. Not ok (Code::internal_error, the detail names the file or
  /// window) when the frame could not be written; the next frame is tried again.
  virtual Outcome show(const cv::Mat& bgr, std::uint64_t index) = 0;

  const SinkSettings& settings() const { return settings_; }
  /// Applies the settings marked live() in sink_parameters() from the next frame on. Throws
  /// std::invalid_argument if `settings` is invalid or differs in a setting that needs a new sink
  /// (and leaves this one unchanged).
  void update_live_settings(const SinkSettings& settings);

 protected:
  SinkSettings settings_;
};

/// Throws std::invalid_argument for invalid settings, std::runtime_error if the sink cannot be
/// opened (unwritable directory, no display).
std::unique_ptr<FrameSink> make_sink(const SinkSettings& settings);

}  // namespace mpar::projector_output
