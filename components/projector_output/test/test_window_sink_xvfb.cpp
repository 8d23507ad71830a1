// SPDX-License-Identifier: Apache-2.0
// The full-screen window sink on a virtual X server (Xvfb + openbox, see docs/stack_notes.md), in the
// same process as the OSMesa renderer: what the window shows is read back from the X server and
// compared with the frame, and a render made after highgui (Qt, which pulls in libGL) has loaded
// must still come out right.
#include <gtest/gtest.h>

#include <mpar/renderer/renderer.hpp>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <string>

#include <opencv2/imgproc.hpp>

#include "mpar/projector_output/frame_sink.hpp"

// X11 last: its headers define macros (Success, None, Status) that collide with Eigen and OpenCV names.
#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>

using namespace mpar;
using namespace std::chrono_literals;

namespace {

bool on_path(const std::string& exe) { return std::system(("command -v " + exe + " > /dev/null 2>&1").c_str()) == 0; }

pid_t spawn(const std::vector<std::string>& argv, int keep_fd = -1) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (int fd = 3; fd < 256; ++fd) {
      if (fd != keep_fd) close(fd);
    }
    execvp(args[0], args.data());
    _exit(127);
  }
  return pid;
}

void stop(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
}

/// Waits for X events (or `slice`) until `done()` or the deadline; true if done.
bool wait_x(Display* d, std::chrono::milliseconds timeout, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    while (XPending(d) > 0) {
      XEvent e;
      XNextEvent(d, &e);
    }
    pollfd p{ConnectionNumber(d), POLLIN, 0};
    // A window's own repaint sends the root no event: re-check at least every 20 ms.
    poll(&p, 1, 20);
  }
  return true;
}

cv::Mat grab(Display* d, int width, int height) {
  XImage* img = XGetImage(d, DefaultRootWindow(d), 0, 0, static_cast<unsigned>(width), static_cast<unsigned>(height),
                          AllPlanes, ZPixmap);
  cv::Mat bgr(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const unsigned long px = XGetPixel(img, x, y);
      bgr.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<std::uint8_t>(px & 0xff), static_cast<std::uint8_t>((px >> 8) & 0xff),
                    static_cast<std::uint8_t>((px >> 16) & 0xff));
    }
  }
  XDestroyImage(img);
  return bgr;
}

/// A virtual 1920x1080 screen with a window manager, reachable only through its Unix socket.
/// One per test binary: highgui's Qt application connects once per process and cannot move to
/// another X server.
class VirtualScreen : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!skip_reason_.empty()) GTEST_SKIP() << skip_reason_;
    ASSERT_TRUE(ready_) << "the virtual screen did not start";
  }
  static void SetUpTestSuite() {
    if (!on_path("Xvfb") || !on_path("openbox")) {
      skip_reason_ = "Xvfb and openbox are needed (.ci/install-deps installs them)";
      return;
    }
    start();
  }
  static void start() {
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    // -displayfd: the server picks a free display and writes its number once it accepts clients.
    xvfb_ = spawn({"Xvfb", "-displayfd", std::to_string(fds[1]), "-screen", "0", "1920x1080x24", "-nolisten", "tcp"},
                  fds[1]);
    close(fds[1]);
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    char c = 0;
    while (poll(&p, 1, 10000) == 1 && read(fds[0], &c, 1) == 1 && c != '\n') number += c;
    close(fds[0]);
    ASSERT_FALSE(number.empty()) << "Xvfb did not report a display within 10 s";
    display_name_ = ":" + number;
    setenv("DISPLAY", display_name_.c_str(), 1);
    display_ = XOpenDisplay(display_name_.c_str());
    ASSERT_NE(display_, nullptr);
    XSelectInput(display_, DefaultRootWindow(display_), PropertyChangeMask | SubstructureNotifyMask);
    openbox_ = spawn({"openbox", "--sm-disable"});
    // The window manager is up once it has set _NET_SUPPORTING_WM_CHECK on the root window.
    const Atom check = XInternAtom(display_, "_NET_SUPPORTING_WM_CHECK", False);
    ASSERT_TRUE(wait_x(display_, 10s, [&] {
      Atom type = 0;
      int format = 0;
      unsigned long n = 0, after = 0;
      unsigned char* data = nullptr;
      XGetWindowProperty(display_, DefaultRootWindow(display_), check, 0, 1, False, XA_WINDOW, &type, &format, &n,
                         &after, &data);
      if (data) XFree(data);
      return n == 1;
    })) << "openbox did not start within 10 s";
    ready_ = true;
  }
  static void TearDownTestSuite() {
    if (display_) XCloseDisplay(display_);
    stop(openbox_);
    stop(xvfb_);
  }

  static inline std::string skip_reason_;
  static inline bool ready_ = false;
  static inline pid_t xvfb_ = -1, openbox_ = -1;
  static inline std::string display_name_;
  static inline Display* display_ = nullptr;
};

cv::Mat test_card() {
  cv::Mat card(1080, 1920, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < 8; ++i) {
    cv::rectangle(card, cv::Rect(i * 240, 0, 240, 540), cv::Scalar(i * 30, 255 - i * 30, (i * 97) % 256), cv::FILLED);
  }
  cv::circle(card, cv::Point(960, 800), 200, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(card, cv::Rect(0, 0, 1920, 1080), cv::Scalar(0, 0, 255), 4);  // the edges must be on screen too
  return card;
}

}  // namespace

TEST_F(VirtualScreen, FullScreenWindowShowsTheFramePixelForPixel) {
  projector_output::SinkSettings s;
  s.sink = "window";
  auto sink = projector_output::make_sink(s);
  const cv::Mat card = test_card();
  ASSERT_EQ(sink->show(card, 0).code, mpar::Code::ok);
  double diff = 1e9;
  const bool shown = wait_x(display_, 15s, [&] {
    diff = cv::norm(grab(display_, 1920, 1080), card, cv::NORM_L1) / (1920.0 * 1080.0 * 3.0);
    return diff < 0.5;
  });
  // Full screen, borderless and unscaled: the screen equals the frame (mean |difference| < 0.5).
  EXPECT_TRUE(shown) << "mean absolute difference between screen and frame " << diff;

  // A new frame replaces the old one.
  const cv::Mat white(1080, 1920, CV_8UC3, cv::Scalar(255, 255, 255));
  ASSERT_EQ(sink->show(white, 1).code, mpar::Code::ok);
  EXPECT_TRUE(wait_x(display_, 15s, [&] { return cv::norm(grab(display_, 1920, 1080), white, cv::NORM_INF) == 0.0; }));
}

TEST_F(VirtualScreen, RendererWorksInTheSameProcessAsTheWindow) {
  projector_output::SinkSettings s;
  s.sink = "window";
  // A second sink in the process (the first test's is gone): highgui must still work.
  auto sink = projector_output::make_sink(s);  // highgui (Qt) and its libGL are loaded from here on
  render::Renderer renderer;
  renderer.add_mesh(
      render::make_box("box", Eigen::Vector3d(0, 0, 2), Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 1, 1)));
  render::PinholeIntrinsics k;
  k.width = 1920;
  k.height = 1080;
  k.fx = k.fy = 1000.0;
  k.cx = 959.5;
  k.cy = 539.5;
  render::Lighting light;
  light.ambient = 1.0;
  renderer.set_projector_enabled(false);
  const auto out = renderer.render(k, Eigen::Isometry3d::Identity(), light, true, true);
  // The box's near face (z = 1.5 m) fills the centre; a render gone to libGL would be empty.
  EXPECT_NEAR(out.depth_m.at<float>(540, 960), 1.5F, 1e-3F);
  EXPECT_GT(out.colour_bgr.at<cv::Vec3b>(540, 960)[0], 100);
  EXPECT_TRUE(std::isnan(out.depth_m.at<float>(5, 5)));
  ASSERT_EQ(sink->show(out.colour_bgr, 0).code, mpar::Code::ok);
  EXPECT_TRUE(wait_x(display_, 15s, [&] {
    return cv::norm(grab(display_, 1920, 1080), out.colour_bgr, cv::NORM_L1) / (1920.0 * 1080.0 * 3.0) < 0.5;
  }));
}
