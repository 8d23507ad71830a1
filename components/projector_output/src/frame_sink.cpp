// SPDX-License-Identifier: Apache-2.0
#include "mpar/projector_output/frame_sink.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace mpar::projector_output {

std::unique_ptr<FrameSink> make_window_sink(const SinkSettings& settings);  // window_sink.cpp

const params::Table<SinkSettings>& sink_parameters() {
  using S = SinkSettings;
  static const params::Table<S> table = {
      params::field("sink", &S::sink, "", "where frames go: a display window (the projector), PNG files, or nowhere")
          .one_of({"null", "file", "window"}),
      params::field("output_dir", &S::output_dir, "", "file: directory of the PNG files frame_<n>.png (created)"),
      params::field("file_every_n", &S::file_every_n, "", "file: write every n-th frame: less disk I/O per frame")
          .at_least(1)
          .live(),
      params::field("max_files", &S::max_files, "", "file: stop writing after this many files (0 = no limit)")
          .at_least(0)
          .live(),
      params::field("window_name", &S::window_name, "", "window: title (one window per name)"),
      params::field("screen_x", &S::screen_x, "px", "window: left of the projector's screen in the desktop"),
      params::field("screen_y", &S::screen_y, "px", "window: top of the projector's screen in the desktop"),
      params::field("fullscreen", &S::fullscreen, "", "window: borderless full screen on that screen"),
  };
  return table;
}

void SinkSettings::validate(const std::string& source) const {
  std::vector<std::string> errors = params::violations(sink_parameters(), *this);
  if (sink == "file" && output_dir.empty())
    errors.push_back("output_dir = \"\": must name a directory for the file sink");
  if (sink == "window" && window_name.empty())
    errors.push_back("window_name = \"\": must name the window for the window sink");
  params::throw_if_any(source, errors);
}

const params::Table<OutputNodeSettings>& output_node_parameters() {
  using S = OutputNodeSettings;
  static const params::Table<S> table = {
      params::field("report_period_s", &S::report_period_s, "s", "period of the frame-timing log line (0 = off)")
          .range(0.0, 3600.0)
          .live(),
  };
  return table;
}

void OutputNodeSettings::validate(const std::string& source) const {
  params::throw_if_any(source, params::violations(output_node_parameters(), *this));
}

void FrameSink::update_live_settings(const SinkSettings& settings) {
  settings.validate("projector_output");
  std::string fixed;
  for (const auto& f : sink_parameters()) {
    if (f.change != params::Change::live && f.get(settings) != f.get(settings_))
      fixed += (fixed.empty() ? "" : ", ") + f.name;
  }
  if (!fixed.empty())
    throw std::invalid_argument("projector_output: " + fixed + " can only be set when the sink is made");
  settings_ = settings;
}

namespace {

class NullSink : public FrameSink {
 public:
  using FrameSink::FrameSink;
  Outcome show(const cv::Mat&, std::uint64_t) override { return Outcome::success(); }
};

class FileSink : public FrameSink {
 public:
  explicit FileSink(const SinkSettings& s) : FrameSink(s) {
    if (mkdir(s.output_dir.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error("projector_output: cannot create output_dir '" + s.output_dir +
                               "': " + std::strerror(errno));
    }
  }
  // settings_ is read per frame: file_every_n and max_files changes apply from the next frame.
  Outcome show(const cv::Mat& bgr, std::uint64_t index) override {
    if (index % static_cast<std::uint64_t>(settings_.file_every_n) != 0) return Outcome::success();
    if (settings_.max_files > 0 && written_ >= settings_.max_files) return Outcome::success();
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%06llu.png", static_cast<unsigned long long>(index));
    const std::string path = settings_.output_dir + name;
    try {
      if (!cv::imwrite(path, bgr)) return Outcome::failure(Code::internal_error, "cannot write " + path);
    } catch (const cv::Exception& e) {
      return Outcome::failure(Code::internal_error, "cannot write " + path + ": " + e.what());
    }
    ++written_;
    return Outcome::success();
  }

 private:
  int written_ = 0;
};

}  // namespace

std::unique_ptr<FrameSink> make_sink(const SinkSettings& settings) {
  settings.validate();
  if (settings.sink == "file") return std::make_unique<FileSink>(settings);
  if (settings.sink == "window") return make_window_sink(settings);
  return std::make_unique<NullSink>(settings);
}

}  // namespace mpar::projector_output
