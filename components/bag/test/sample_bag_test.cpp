// SPDX-License-Identifier: Apache-2.0
// The interop sample (hand-written CDR) read back and checked field by field in C++.
#include <gtest/gtest.h>

#include <map>

#include "mpar/bag/reader.hpp"
#include "sample_bag.hpp"
#include "test_util.hpp"

namespace mpar::bag {
namespace {

TEST(SampleBag, EveryFieldChecksOutForEveryCompression) {
  testing::TempDir dir;
  const testing::SampleSpec spec;
  for (Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    WriterOptions o;
    o.compression = c;
    o.chunk_size_bytes = 2048;
    const std::string path = dir.file("s.mcap");
    ASSERT_TRUE(testing::write_sample_bag(path, o, spec).ok());
    McapReader r;
    ASSERT_TRUE(r.open(path).ok());
    std::map<std::string, int> count;
    ASSERT_TRUE(r.read_messages({}, [&](const MessageView& m) {
                   int frame = -1;
                   const std::string e = testing::check_sample_message(spec, m.channel->topic, m.data, m.size, &frame);
                   EXPECT_EQ(e, "") << m.channel->topic;
                   EXPECT_EQ(static_cast<int>(m.sequence), frame);
                   EXPECT_EQ(m.schema->encoding, "ros2msg");
                   ++count[m.channel->topic];
                   return true;
                 }).ok());
    EXPECT_EQ(count[testing::kImageTopic], spec.frames);
    EXPECT_EQ(count[testing::kTfTopic], spec.frames);
    EXPECT_EQ(count[testing::kCloudTopic], spec.frames);
  }
}

TEST(SampleBag, CheckerDetectsWrongFields) {
  const testing::SampleSpec spec;
  int frame = -1;
  auto img = testing::image_cdr(spec, 3);
  EXPECT_EQ(testing::check_sample_message(spec, testing::kImageTopic, img.data(), img.size(), &frame), "");
  EXPECT_EQ(frame, 3);
  img[img.size() - 1] ^= 1;
  EXPECT_NE(testing::check_sample_message(spec, testing::kImageTopic, img.data(), img.size(), &frame), "");
  auto tf = testing::tf_cdr(spec, 5);
  tf[tf.size() - 3] ^= 0x10;  // inside the last quaternion's w
  EXPECT_NE(testing::check_sample_message(spec, testing::kTfTopic, tf.data(), tf.size(), &frame), "");
  auto cloud = testing::cloud_cdr(spec, 2);
  EXPECT_EQ(testing::check_sample_message(spec, testing::kCloudTopic, cloud.data(), cloud.size(), &frame), "");
  EXPECT_NE(testing::check_sample_message(spec, testing::kCloudTopic, cloud.data(), cloud.size() - 20, &frame), "");
  EXPECT_NE(testing::check_sample_message(spec, "/other", cloud.data(), cloud.size(), &frame), "");
}

}  // namespace
}  // namespace mpar::bag
