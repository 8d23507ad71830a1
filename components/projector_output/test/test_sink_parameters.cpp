// SPDX-License-Identifier: Apache-2.0
// SinkSettings' and the node's parameter tables: the README shows them, the file sink's live
// settings change a running sink from the next frame, the others are refused; a failed write is
// an internal_error outcome.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <set>
#include <string>

#include <mpar/testing/readme_parameters.hpp>

#include "mpar/projector_output/frame_sink.hpp"

namespace mpar::projector_output {
namespace {

bool exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

std::string frame_file(const std::string& dir, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "/frame_%06d.png", index);
  return dir + name;
}

// A fresh, empty output directory of its own per test.
std::string empty_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + name;
  mkdir(dir.c_str(), 0755);
  for (int i = 0; i < 20; ++i) std::remove(frame_file(dir, i).c_str());
  return dir;
}

TEST(SinkParameters, ReadmeTablesAreTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projector_output",
                                                        params::markdown_table(sink_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "projector_output_node",
                                                        params::markdown_table(output_node_parameters())));
}

TEST(SinkParameters, DefaultsKeepEveryRuleAndNamesAreUnique) {
  EXPECT_NO_THROW(SinkSettings{}.validate());
  EXPECT_NO_THROW(OutputNodeSettings{}.validate());
  std::set<std::string> names;
  for (const auto& f : sink_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  for (const auto& f : output_node_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
}

TEST(SinkParameters, LiveEveryNTakesEffectOnTheNextFrame) {
  SinkSettings s;
  s.sink = "file";
  s.output_dir = empty_dir("sink_live_every_n");
  auto sink = make_sink(s);
  const cv::Mat frame(4, 6, CV_8UC3, cv::Scalar(1, 2, 3));
  for (int i = 0; i < 4; ++i) ASSERT_EQ(sink->show(frame, static_cast<std::uint64_t>(i)).code, Code::ok);
  s.file_every_n = 3;
  s.max_files = 6;  // 4 written + 2 more
  sink->update_live_settings(s);
  for (int i = 4; i < 20; ++i) ASSERT_EQ(sink->show(frame, static_cast<std::uint64_t>(i)).code, Code::ok);
  // Before the change every frame, after it every third (6, 9) until the limit of 6 files.
  for (int i = 0; i < 20; ++i) {
    const bool expected = i < 4 || i == 6 || i == 9;
    EXPECT_EQ(exists(frame_file(s.output_dir, i)), expected) << i;
  }
}

TEST(SinkParameters, SettingsThatNeedANewSinkAreRefused) {
  SinkSettings s;
  s.sink = "file";
  s.output_dir = empty_dir("sink_refused");
  auto sink = make_sink(s);
  SinkSettings other = s;
  other.sink = "null";
  other.output_dir = "elsewhere";
  try {
    sink->update_live_settings(other);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "projector_output: sink, output_dir can only be set when the sink is made");
  }
  other = s;
  other.file_every_n = 0;  // breaks the rule: refused, sink unchanged
  EXPECT_THROW(sink->update_live_settings(other), std::invalid_argument);
  EXPECT_EQ(sink->settings().file_every_n, 1);
  EXPECT_EQ(sink->settings().sink, "file");
}

TEST(SinkParameters, AFailedWriteIsAnInternalErrorAndTheNextFrameIsTriedAgain) {
  SinkSettings s;
  s.sink = "file";
  s.output_dir = empty_dir("sink_failed_write");
  auto sink = make_sink(s);
  const cv::Mat frame(4, 6, CV_8UC3, cv::Scalar(1, 2, 3));
  ASSERT_EQ(rmdir(s.output_dir.c_str()), 0);  // the directory vanishes under the sink
  const Outcome failed = sink->show(frame, 0);
  EXPECT_EQ(failed.code, Code::internal_error);
  mkdir(s.output_dir.c_str(), 0755);
  EXPECT_EQ(sink->show(frame, 1).code, Code::ok);
  EXPECT_TRUE(exists(frame_file(s.output_dir, 1)));
}

}  // namespace
}  // namespace mpar::projector_output
