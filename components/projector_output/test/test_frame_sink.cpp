// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "mpar/projector_output/frame_sink.hpp"

using namespace mpar::projector_output;

TEST(FrameSink, FileSinkWritesEveryNthFrameUpToTheLimit) {
  SinkSettings s;
  s.sink = "file";
  s.output_dir = ::testing::TempDir() + "projector_frames_test";
  s.file_every_n = 2;
  s.max_files = 2;
  auto sink = make_sink(s);
  cv::Mat frame(4, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  for (std::uint64_t i = 0; i < 10; ++i) ASSERT_EQ(sink->show(frame, i).code, mpar::Code::ok);
  const cv::Mat back = cv::imread(s.output_dir + "/frame_000002.png");
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::norm(back, frame, cv::NORM_INF), 0.0);
  EXPECT_TRUE(cv::imread(s.output_dir + "/frame_000004.png").empty()) << "max_files exceeded";
  EXPECT_TRUE(cv::imread(s.output_dir + "/frame_000001.png").empty()) << "file_every_n ignored";
}

TEST(FrameSink, BadSettingsAndUnopenableSinksAreClearErrors) {
  SinkSettings s;
  s.sink = "hdmi";
  s.file_every_n = 0;
  try {
    make_sink(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sink = \"hdmi\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("file_every_n = 0"), std::string::npos) << e.what();
  }
  SinkSettings f;
  f.sink = "file";
  f.output_dir = "/proc/not_writable/frames";
  EXPECT_THROW(make_sink(f), std::runtime_error);
  SinkSettings w;
  w.sink = "window";
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  EXPECT_THROW(make_sink(w), std::runtime_error);
}
