// SPDX-License-Identifier: Apache-2.0
// Interop, foreign bag: tests/data/planar_wall.mcap rewritten by the reference TypeScript stack
// alone (tests/mcap_interop/rewrite_foreign.js: @mcap/core McapWriter + rosmsg2-serialization,
// rosbag2's layout) is played by our player into the planar pipeline, which must track and
// project every frame as on our own bag. ctest runs the rewrite first (fixture foreign_bag) and
// passes the file in MPAR_FOREIGN_BAG.
#include <cstdlib>

#include "planar_replay_setup.hpp"

TEST(ForeignBag, OurPlayerFeedsThePipelineFromABagOurWriterNeverTouched) {
  const char* bag = std::getenv("MPAR_FOREIGN_BAG");
  ASSERT_NE(bag, nullptr) << "set MPAR_FOREIGN_BAG to the rewritten bag (ctest does)";
  mpar::bag::McapReader reader;
  ASSERT_TRUE(reader.open(bag).ok()) << bag;
  EXPECT_EQ(reader.header().profile, "ros2");
  EXPECT_EQ(reader.header().library.rfind("mcap-ts", 0), 0U) << "written by " << reader.header().library;
  mpar_test::expect_planar_replay_matches_ground_truth(bag);
}
