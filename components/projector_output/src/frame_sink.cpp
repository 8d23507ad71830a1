#include "mpar/projector_output/frame_sink.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace mpar::projector_output {

std::unique_ptr<FrameSink> make_window_sink(const SinkSettings& settings);  // window_sink.cpp

void SinkSettings::validate(const std::string& source) const {
  std::string errors;
  auto add = [&](const std::string& e) { errors += (errors.empty() ? "" : "; ") + e; };
  if (sink != "null" && sink != "file" && sink != "window") add("sink '" + sink + "' must be null, file or window");
  if (file_every_n < 1) add("file_every_n must be >= 1");
  if (max_files < 0) add("max_files must be >= 0");
  if (sink == "file" && output_dir.empty()) add("output_dir must not be empty for the file sink");
  if (!errors.empty()) throw std::invalid_argument(source + ": " + errors);
}

namespace {

class NullSink : public FrameSink {
 public:
  bool show(const cv::Mat&, std::uint64_t, std::string&) override { return true; }
};

class FileSink : public FrameSink {
 public:
  explicit FileSink(const SinkSettings& s) : s_(s) {
    if (mkdir(s_.output_dir.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error("projector_output: cannot create output_dir '" + s_.output_dir + "': " + std::strerror(errno));
    }
  }
  bool show(const cv::Mat& bgr, std::uint64_t index, std::string& error) override {
    if (index % static_cast<std::uint64_t>(s_.file_every_n) != 0) return true;
    if (s_.max_files > 0 && written_ >= s_.max_files) return true;
    char name[64];
    std::snprintf(name, sizeof name, "/frame_%06llu.png", static_cast<unsigned long long>(index));
    const std::string path = s_.output_dir + name;
    try {
      if (!cv::imwrite(path, bgr)) {
        error = "cannot write " + path;
        return false;
      }
    } catch (const cv::Exception& e) {
      error = "cannot write " + path + ": " + e.what();
      return false;
    }
    ++written_;
    return true;
  }

 private:
  SinkSettings s_;
  int written_ = 0;
};

}  // namespace

std::unique_ptr<FrameSink> make_sink(const SinkSettings& settings) {
  settings.validate();
  if (settings.sink == "file") return std::make_unique<FileSink>(settings);
  if (settings.sink == "window") return make_window_sink(settings);
  return std::make_unique<NullSink>();
}

}  // namespace mpar::projector_output
