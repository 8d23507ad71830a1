// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <mpar/camera_capture/frame_source.hpp>

#include "test_support.hpp"

using namespace mpar::camera_capture;
using mpar::Code;
using mpar::camera_capture::test::frame_index;
using mpar::camera_capture::test::TempDir;
using mpar::camera_capture::test::write_numbered_png;
using mpar::camera_capture::test::write_text;

namespace {

constexpr int kW = 32;
constexpr int kH = 24;

// A non-looping file source past its last frame.
bool at_end(const Frame& f) { return f.end && f.outcome.code == Code::insufficient_data && f.image.empty(); }

// Expects a runtime_error whose message contains every one of `parts`.
template <class F>
void expect_error_naming(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const std::exception& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

}  // namespace

TEST(ImageSequence, ReadsFilesInSortedNameOrderAndEnds) {
  TempDir dir;
  // Written out of order, with names whose sorted order is the capture order.
  for (int i : {2, 0, 10, 1}) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", i);
    write_numbered_png(dir.file(name), i, kW, kH);
  }
  write_text(dir.file("notes.txt"), "not an image");
  ImageSequenceSource source(dir.path(), "bgr8", 0.0, false);
  ASSERT_EQ(source.files().size(), 4u);
  EXPECT_EQ(source.frame_size(), cv::Size(kW, kH));
  EXPECT_EQ(source.encoding(), "bgr8");
  for (int expected : {0, 1, 2, 10}) {
    const Frame f = source.read();
    ASSERT_EQ(f.outcome.code, Code::ok) << f.outcome.detail;
    EXPECT_EQ(f.image.type(), CV_8UC3);
    EXPECT_EQ(f.image.size(), cv::Size(kW, kH));
    EXPECT_EQ(frame_index(f.image), expected) << f.origin;
  }
  EXPECT_TRUE(at_end(source.read()));
  EXPECT_TRUE(at_end(source.read()));
}

TEST(ImageSequence, LoopStartsOver) {
  TempDir dir;
  for (int i = 0; i < 3; ++i) write_numbered_png(dir.file("img" + std::to_string(i) + ".png"), i, kW, kH);
  ImageSequenceSource source(dir.path(), "bgr8", 30.0, true);
  EXPECT_DOUBLE_EQ(source.playback_rate_hz(), 30.0);
  for (int expected : {0, 1, 2, 0, 1, 2, 0}) {
    const Frame f = source.read();
    ASSERT_EQ(f.outcome.code, Code::ok) << f.outcome.detail;
    EXPECT_EQ(frame_index(f.image), expected);
  }
}

TEST(ImageSequence, GlobSelectsMatchingFilesSorted) {
  TempDir dir;
  write_numbered_png(dir.file("a_1.png"), 1, kW, kH);
  write_numbered_png(dir.file("a_0.png"), 0, kW, kH);
  write_numbered_png(dir.file("b_5.png"), 5, kW, kH);
  ImageSequenceSource source(dir.file("a_*.png"), "bgr8", 0.0, false);
  ASSERT_EQ(source.files().size(), 2u);
  EXPECT_EQ(frame_index(source.read().image), 0);
  EXPECT_EQ(frame_index(source.read().image), 1);
  EXPECT_TRUE(at_end(source.read()));
}

TEST(ImageSequence, Mono8DecodesToOneChannel) {
  TempDir dir;
  write_numbered_png(dir.file("0.png"), 40, kW, kH);
  ImageSequenceSource source(dir.path(), "mono8", 0.0, false);
  const Frame f = source.read();
  ASSERT_EQ(f.outcome.code, Code::ok);
  EXPECT_EQ(f.image.type(), CV_8UC1);
  EXPECT_EQ(f.image.size(), cv::Size(kW, kH));
}

TEST(ImageSequence, JpgFilesCount) {
  TempDir dir;
  ASSERT_TRUE(cv::imwrite(dir.file("x.JPG"), mpar::camera_capture::test::numbered_frame(3, kW, kH)));
  ImageSequenceSource source(dir.path(), "bgr8", 0.0, false);
  EXPECT_EQ(source.files().size(), 1u);
  EXPECT_EQ(source.read().outcome.code, Code::ok);
}

TEST(ImageSequence, UnreadableFileMidSequenceIsAnErrorAndTheNextFrameContinues) {
  TempDir dir;
  write_numbered_png(dir.file("f0.png"), 0, kW, kH);
  write_text(dir.file("f1.png"), "this is not a PNG");
  write_numbered_png(dir.file("f2.png"), 2, kW, kH);
  write_numbered_png(dir.file("f3.png"), 3, kW + 2, kH);  // wrong size
  write_numbered_png(dir.file("f4.png"), 4, kW, kH);
  ImageSequenceSource source(dir.path(), "bgr8", 0.0, false);
  Frame f = source.read();
  ASSERT_EQ(f.outcome.code, Code::ok);
  EXPECT_EQ(frame_index(f.image), 0);
  f = source.read();
  EXPECT_EQ(f.outcome.code, Code::invalid_input);  // does not decode
  EXPECT_FALSE(f.end);
  EXPECT_TRUE(f.image.empty());
  f = source.read();
  ASSERT_EQ(f.outcome.code, Code::ok) << f.outcome.detail;
  EXPECT_EQ(frame_index(f.image), 2);
  f = source.read();
  EXPECT_EQ(f.outcome.code, Code::invalid_input);  // another size
  EXPECT_TRUE(f.image.empty());
  f = source.read();
  ASSERT_EQ(f.outcome.code, Code::ok) << f.outcome.detail;
  EXPECT_EQ(frame_index(f.image), 4);
  EXPECT_TRUE(at_end(source.read()));
}

TEST(ImageSequence, SizeComesFromTheFirstReadableFile) {
  TempDir dir;
  write_text(dir.file("0.png"), "broken");
  write_numbered_png(dir.file("1.png"), 1, kW, kH);
  ImageSequenceSource source(dir.path(), "bgr8", 0.0, false);
  EXPECT_EQ(source.frame_size(), cv::Size(kW, kH));
  EXPECT_EQ(source.read().outcome.code, Code::invalid_input);
  EXPECT_EQ(source.read().outcome.code, Code::ok);
}

TEST(ImageSequence, BadInputsThrowNamingThePath) {
  TempDir dir;
  const std::string missing = dir.file("no_such_dir");
  expect_error_naming([&] { ImageSequenceSource s(missing, "bgr8", 0.0, false); }, {missing, "does not exist"});
  write_text(dir.file("readme.txt"), "x");
  expect_error_naming([&] { ImageSequenceSource s(dir.path(), "bgr8", 0.0, false); }, {dir.path(), "no PNG or JPG"});
  const std::string pattern = dir.file("*.png");
  expect_error_naming([&] { ImageSequenceSource s(pattern, "bgr8", 0.0, false); }, {pattern, "matches no files"});
  write_text(dir.file("bad.png"), "x");
  expect_error_naming([&] { ImageSequenceSource s(dir.path(), "bgr8", 0.0, false); }, {dir.path(), "can be decoded"});
  expect_error_naming([&] { ImageSequenceSource s(dir.path(), "rgb16", 0.0, false); }, {"rgb16"});
  expect_error_naming([&] { ImageSequenceSource s(dir.file("readme.txt"), "bgr8", 0.0, false); }, {"not a directory"});
}

TEST(VideoCapture, MissingV4l2DeviceIsAClearError) {
  expect_error_naming(
      [] {
        VideoCaptureSource::open_device("/dev/video99", {640, 480}, 30.0, "", "bgr8");
      },
      {"V4L2 device '/dev/video99'", "does not exist"});
  expect_error_naming(
      [] {
        VideoCaptureSource::open_device("99", {640, 480}, 30.0, "", "bgr8");
      },
      {"V4L2 device '99'", "/dev/video99"});
  CaptureSettings s;
  s.source = "v4l2";
  s.device = "/dev/video99";
  expect_error_naming([&] { make_frame_source(s, {640, 480}); }, {"/dev/video99"});
}

TEST(VideoCapture, MissingOrUndecodableVideoFileIsAClearError) {
  TempDir dir;
  const std::string missing = dir.file("missing.avi");
  expect_error_naming([&] { VideoCaptureSource::open_file(missing, "bgr8", 0.0, false); }, {missing, "does not exist"});
  const std::string junk = dir.file("junk.avi");
  write_text(junk, "not a video at all");
  expect_error_naming([&] { VideoCaptureSource::open_file(junk, "bgr8", 0.0, false); }, {junk});
}

TEST(VideoCapture, PlaysAVideoFileAndLoops) {
  TempDir dir;
  const std::string file = dir.file("clip.avi");
  {
    cv::VideoWriter writer(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, cv::Size(64, 48));
    if (!writer.isOpened()) GTEST_SKIP() << "no OpenCV video writer backend for MJPG/AVI";
    for (int i = 0; i < 3; ++i) writer.write(mpar::camera_capture::test::numbered_frame(60 * i, 64, 48));
  }
  auto once = VideoCaptureSource::open_file(file, "bgr8", 0.0, false);
  EXPECT_EQ(once->frame_size(), cv::Size(64, 48));
  for (int i = 0; i < 3; ++i) {
    const Frame f = once->read();
    ASSERT_EQ(f.outcome.code, Code::ok) << f.outcome.detail;
    EXPECT_NEAR(frame_index(f.image), 60 * i, 6);  // MJPG is lossy
  }
  EXPECT_TRUE(at_end(once->read()));

  auto looped = VideoCaptureSource::open_file(file, "mono8", 25.0, true);
  EXPECT_DOUBLE_EQ(looped->playback_rate_hz(), 25.0);
  for (int i = 0; i < 7; ++i) {
    const Frame f = looped->read();
    ASSERT_EQ(f.outcome.code, Code::ok) << "read " << i << ": " << f.outcome.detail;
    EXPECT_EQ(f.image.type(), CV_8UC1);
  }
}

TEST(Conversion, ConvertsDepthsAndChannels) {
  const cv::Mat sixteen(4, 4, CV_16UC1, cv::Scalar(65535));
  const cv::Mat bgr = convert_to_encoding(sixteen, "bgr8");
  EXPECT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0)[2], 255);
  const cv::Mat bgra(4, 4, CV_8UC4, cv::Scalar(10, 20, 30, 255));
  EXPECT_EQ(convert_to_encoding(bgra, "bgr8").type(), CV_8UC3);
  EXPECT_EQ(convert_to_encoding(bgra, "mono8").type(), CV_8UC1);
  EXPECT_THROW(convert_to_encoding(cv::Mat(2, 2, CV_32FC1), "mono8"), std::invalid_argument);
  EXPECT_THROW(convert_to_encoding(cv::Mat(2, 2, CV_8UC2), "mono8"), std::invalid_argument);
  EXPECT_THROW(convert_to_encoding(bgra, "yuv"), std::invalid_argument);
}
