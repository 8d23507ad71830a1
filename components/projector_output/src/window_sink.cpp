// SPDX-License-Identifier: Apache-2.0
// Full-screen borderless window on the projector's screen (OpenCV highgui).
// highgui's Qt backend binds its application object and X connection to the thread that first
// calls it, so every highgui call of the process runs on one GUI thread that lives until exit;
// window sinks (several, or one re-created after a reconfiguration) hand their work to it.
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <opencv2/highgui.hpp>

#include "mpar/projector_output/frame_sink.hpp"

namespace mpar::projector_output {

namespace {

class GuiThread {
 public:
  static GuiThread& instance() {
    static GuiThread gui;
    return gui;
  }

  /// Runs `task` on the GUI thread and waits for it; rethrows what it threw.
  void run(const std::function<void()>& task) {
    std::exception_ptr error;
    bool done = false;
    {
      std::lock_guard<std::mutex> l(m_);
      tasks_.push_back([&] {
        try {
          task();
        } catch (...) {
          error = std::current_exception();
        }
        std::lock_guard<std::mutex> dl(m_);
        done = true;
      });
    }
    cv_.notify_all();
    std::unique_lock<std::mutex> l(m_);
    done_cv_.wait(l, [&] { return done; });
    if (error) std::rethrow_exception(error);
  }

  /// Queues the newest frame of a window (an older one not yet shown is replaced).
  void post(const std::string& window, const cv::Mat& bgr) {
    {
      std::lock_guard<std::mutex> l(m_);
      bgr.copyTo(frames_[window]);
    }
    cv_.notify_all();
  }

  /// Opens a borderless window on the screen the settings name. Throws cv::Exception.
  void open(const SinkSettings& s) {
    run([&] {
      // Under a window manager (openbox on Xvfb) full screen must be set last (docs/stack_notes.md).
      cv::namedWindow(s.window_name, cv::WINDOW_NORMAL | cv::WINDOW_GUI_NORMAL);
      cv::moveWindow(s.window_name, s.screen_x, s.screen_y);
      if (s.fullscreen) cv::setWindowProperty(s.window_name, cv::WND_PROP_FULLSCREEN, cv::WINDOW_FULLSCREEN);
      ++windows_open_;
    });
  }

  void close(const std::string& window) {
    {
      std::lock_guard<std::mutex> l(m_);
      frames_.erase(window);
    }
    run([&] {
      cv::destroyWindow(window);
      --windows_open_;
    });
  }

 private:
  GuiThread() : thread_([this] { loop(); }) {}
  ~GuiThread() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  void loop() {
    std::unique_lock<std::mutex> l(m_);
    while (!stop_) {
      // Wake at least every 30 ms so the toolkit keeps processing its events.
      cv_.wait_for(l, std::chrono::milliseconds(30), [&] { return stop_ || !tasks_.empty() || !frames_.empty(); });
      std::deque<std::function<void()>> tasks;
      tasks.swap(tasks_);
      std::map<std::string, cv::Mat> frames;
      frames.swap(frames_);
      l.unlock();
      for (auto& t : tasks) t();
      if (!tasks.empty()) done_cv_.notify_all();
      for (const auto& [window, frame] : frames) cv::imshow(window, frame);
      if (windows_open_ > 0) cv::waitKey(1);
      l.lock();
    }
  }

  int windows_open_ = 0;  // touched on the GUI thread only
  std::mutex m_;
  std::condition_variable cv_, done_cv_;
  std::deque<std::function<void()>> tasks_;
  std::map<std::string, cv::Mat> frames_;
  bool stop_ = false;
  std::thread thread_;
};

class WindowSink : public FrameSink {
 public:
  explicit WindowSink(const SinkSettings& s) : FrameSink(s) {
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
      throw std::runtime_error("projector_output: sink 'window' needs a display (DISPLAY is not set)");
    }
    try {
      GuiThread::instance().open(settings_);
    } catch (const cv::Exception& e) {
      throw std::runtime_error("projector_output: cannot open window '" + settings_.window_name + "': " + e.what());
    }
  }
  ~WindowSink() override { GuiThread::instance().close(settings_.window_name); }
  // Posting cannot fail: the GUI thread shows the newest frame of each window.
  Outcome show(const cv::Mat& bgr, std::uint64_t) override {
    GuiThread::instance().post(settings_.window_name, bgr);
    return Outcome::success();
  }
};

}  // namespace

std::unique_ptr<FrameSink> make_window_sink(const SinkSettings& settings) {
  return std::make_unique<WindowSink>(settings);
}

}  // namespace mpar::projector_output
