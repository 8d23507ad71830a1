// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "mpar/runtime/names.hpp"

using namespace mpar::rt;

TEST(Names, ExpandsRelativePrivateAndAbsolute) {
  EXPECT_EQ(expand_topic_name("camera/image_raw", "/robot1", "det"), "/robot1/camera/image_raw");
  EXPECT_EQ(expand_topic_name("camera/image_raw", "/", "det"), "/camera/image_raw");
  EXPECT_EQ(expand_topic_name("~/debug", "/robot1", "det"), "/robot1/det/debug");
  EXPECT_EQ(expand_topic_name("/tf", "/robot1", "det"), "/tf");
}

TEST(Names, RemapsMatchExpandedNames) {
  std::map<std::string, std::string> remaps{{"camera/image_raw", "/cam0/image"}};
  EXPECT_EQ(resolve_topic_name("camera/image_raw", "/r", "n", remaps), "/cam0/image");
  EXPECT_EQ(resolve_topic_name("/r/camera/image_raw", "/r", "n", remaps), "/cam0/image");
  EXPECT_EQ(resolve_topic_name("other", "/r", "n", remaps), "/r/other");
}

TEST(Names, DdsMangling) { EXPECT_EQ(dds_topic_name("/ns/camera/image_raw"), "rt/ns/camera/image_raw"); }

TEST(Names, RejectsInvalidNames) {
  EXPECT_THROW(expand_topic_name("", "/", "n"), std::invalid_argument);
  EXPECT_THROW(expand_topic_name("a//b", "/", "n"), std::invalid_argument);
  EXPECT_THROW(expand_topic_name("1abc", "/", "n"), std::invalid_argument);
  EXPECT_THROW(expand_topic_name("a b", "/", "n"), std::invalid_argument);
  EXPECT_THROW(validate_namespace("robot1"), std::invalid_argument);
  EXPECT_THROW(validate_node_name("a/b"), std::invalid_argument);
}
