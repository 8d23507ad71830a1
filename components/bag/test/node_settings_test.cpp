// SPDX-License-Identifier: Apache-2.0
// The recorder's and the player's parameter tables: the README shows them, the defaults keep
// their rules, the cross-field rules are listed, and the live settings change what the nodes
// compute from them (recording limits, the playback clock).
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include <mpar/bag/node_settings.hpp>
#include <mpar/testing/readme_parameters.hpp>

namespace mpar::bag {
namespace {

TEST(NodeSettings, ReadmeTablesAreTheTables) {
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "recorder",
                                                        params::markdown_table(recorder_parameters())));
  EXPECT_TRUE(mpar::testing::readme_has_parameter_table(MPAR_COMPONENT_README, "player",
                                                        params::markdown_table(player_parameters())));
}

TEST(NodeSettings, DefaultsKeepTheTableRulesAndNamesAreUnique) {
  EXPECT_TRUE(params::violations(recorder_parameters(), RecorderSettings{}).empty());
  EXPECT_TRUE(params::violations(player_parameters(), PlayerSettings{}).empty());
  std::set<std::string> names;
  for (const auto& f : recorder_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  names.clear();
  for (const auto& f : player_parameters()) EXPECT_TRUE(names.insert(f.name).second) << f.name;
  // The names mpar_bag's command line sets.
  for (const char* n : {"rate", "loop", "start_offset_s", "publish_clock", "topics", "wait_for_subscribers"}) {
    EXPECT_EQ(names.count(n), 1u) << n;
  }
  const WriterOptions w = RecorderSettings{}.writer_options();
  EXPECT_EQ(w.compression, Compression::kZstd);
  EXPECT_EQ(w.compression_level, -3);
  EXPECT_EQ(w.chunk_size_bytes, 4u << 20);
  EXPECT_TRUE(w.background_thread);
  EXPECT_NO_THROW(w.validate());
}

TEST(NodeSettings, CrossFieldRulesAreListedWithTheTableRules) {
  RecorderSettings r;  // neither topics nor all
  r.stop_topic = "camera/image_raw";
  r.compression_level = 30;
  try {
    r.validate("node '/recorder'");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "node '/recorder': invalid settings:\n"
                 "  compression_level = 30: must be [-7, 19]\n"
                 "  topics = [], all = false: give 'topics' or set 'all: true'\n"
                 "  stop_topic = \"camera/image_raw\", stop_count = 0: stop_topic and stop_count go together");
  }
  r.all = true;
  r.compression_level = 19;
  r.stop_count = 8;
  EXPECT_NO_THROW(r.validate());

  PlayerSettings p;
  p.lockstep_ack_topic = "tags/detections";
  p.rate = 0.0;
  try {
    p.validate("node '/player'");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "node '/player': invalid settings:\n"
                 "  rate = 0.0: must be [0.001, 1000]\n"
                 "  bag = \"\": parameter 'bag' is required\n"
                 "  lockstep_trigger_topic = \"\", lockstep_ack_topic = \"tags/detections\": lockstep_trigger_topic "
                 "and lockstep_ack_topic go together");
  }
}

TEST(NodeSettings, LiveLimitsTakeEffectOnTheNextCheck) {
  RecorderSettings s;
  s.all = true;
  EXPECT_FALSE(recording_limited(s));
  EXPECT_FALSE(recording_limit_reached(s, 1e6, 1000000, 0));
  s.max_messages = 100;
  EXPECT_TRUE(recording_limited(s));
  EXPECT_FALSE(recording_limit_reached(s, 10.0, 50, 0));
  s.max_messages = 50;  // lowered while recording: the 50th message closes the bag
  EXPECT_TRUE(recording_limit_reached(s, 10.0, 50, 0));
  s.max_messages = 0;
  s.max_duration_s = 10.0;
  EXPECT_FALSE(recording_limit_reached(s, 9.99, 50, 0));
  EXPECT_TRUE(recording_limit_reached(s, 10.0, 50, 0));
  s.max_duration_s = 0.0;
  s.stop_topic = "t";
  s.stop_count = 3;
  EXPECT_FALSE(recording_limit_reached(s, 10.0, 50, 2));
  EXPECT_TRUE(recording_limit_reached(s, 10.0, 50, 3));
}

TEST(NodeSettings, LiveRateChangeKeepsThePositionAndScalesTheRest) {
  constexpr std::int64_t kWall0 = 1'000'000'000;
  constexpr std::uint64_t kLog0 = 1'700'000'000'000'000'000ull;  // a 2023 stamp, as in a real bag
  PlaybackClock clock(1.0);
  clock.start(kWall0, kLog0);
  EXPECT_EQ(clock.due_wall_ns(kLog0), kWall0);
  EXPECT_EQ(clock.due_wall_ns(kLog0 + 1'000'000'000), kWall0 + 1'000'000'000);
  // Half a second in, twice as fast: what was due at 0.5 s stays due then, the rest of the
  // bag's second takes 0.25 s.
  clock.set_rate(2.0, kWall0 + 500'000'000);
  EXPECT_EQ(clock.due_wall_ns(kLog0 + 500'000'000), kWall0 + 500'000'000);
  EXPECT_EQ(clock.due_wall_ns(kLog0 + 1'000'000'000), kWall0 + 750'000'000);
  EXPECT_EQ(clock.due_wall_ns(kLog0), kWall0 + 250'000'000);  // an earlier message: due in the past
  // At 0.75 s, half of real time: 2 s of wall time per second of the bag.
  clock.set_rate(0.5, kWall0 + 750'000'000);
  EXPECT_EQ(clock.due_wall_ns(kLog0 + 2'000'000'000), kWall0 + 750'000'000 + 2'000'000'000);
  EXPECT_DOUBLE_EQ(clock.rate(), 0.5);
  EXPECT_THROW(clock.set_rate(0.0, kWall0), std::invalid_argument);
  EXPECT_DOUBLE_EQ(clock.rate(), 0.5);
  EXPECT_THROW(PlaybackClock(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace mpar::bag
