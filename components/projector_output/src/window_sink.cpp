// Full-screen borderless window on the projector's screen (OpenCV highgui). All highgui calls
// run on one thread of the sink's own, as GUI toolkits require.
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <opencv2/highgui.hpp>

#include "mpar/projector_output/frame_sink.hpp"

namespace mpar::projector_output {

namespace {

class WindowSink : public FrameSink {
 public:
  explicit WindowSink(const SinkSettings& s) : s_(s) {
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
      throw std::runtime_error("projector_output: sink 'window' needs a display (DISPLAY is not set)");
    }
    gui_ = std::thread([this] { run(); });
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return started_; });
    if (!error_.empty()) {
      l.unlock();
      gui_.join();
      throw std::runtime_error("projector_output: cannot open window: " + error_);
    }
  }
  ~WindowSink() override {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    if (gui_.joinable()) gui_.join();
  }
  bool show(const cv::Mat& bgr, std::uint64_t, std::string&) override {
    {
      std::lock_guard<std::mutex> l(m_);
      bgr.copyTo(latest_);
      fresh_ = true;
    }
    cv_.notify_all();
    return true;
  }

 private:
  void run() {
    try {
      // Under a window manager (openbox on Xvfb) full screen must be set last (DESIGN §10).
      cv::namedWindow(s_.window_name, cv::WINDOW_NORMAL | cv::WINDOW_GUI_NORMAL);
      cv::moveWindow(s_.window_name, s_.screen_x, s_.screen_y);
      if (s_.fullscreen) cv::setWindowProperty(s_.window_name, cv::WND_PROP_FULLSCREEN, cv::WINDOW_FULLSCREEN);
    } catch (const cv::Exception& e) {
      std::lock_guard<std::mutex> l(m_);
      error_ = e.what();
      started_ = true;
      cv_.notify_all();
      return;
    }
    {
      std::lock_guard<std::mutex> l(m_);
      started_ = true;
    }
    cv_.notify_all();
    while (true) {
      cv::Mat frame;
      {
        std::unique_lock<std::mutex> l(m_);
        // Wake at least every 30 ms so the toolkit keeps processing its events.
        cv_.wait_for(l, std::chrono::milliseconds(30), [&] { return fresh_ || stop_; });
        if (stop_) break;
        if (fresh_) {
          frame = latest_;
          latest_ = cv::Mat();
          fresh_ = false;
        }
      }
      if (!frame.empty()) cv::imshow(s_.window_name, frame);
      cv::waitKey(1);
    }
    cv::destroyWindow(s_.window_name);
  }

  SinkSettings s_;
  std::thread gui_;
  std::mutex m_;
  std::condition_variable cv_;
  cv::Mat latest_;
  bool fresh_ = false, stop_ = false, started_ = false;
  std::string error_;
};

}  // namespace

std::unique_ptr<FrameSink> make_window_sink(const SinkSettings& settings) { return std::make_unique<WindowSink>(settings); }

}  // namespace mpar::projector_output
