// SPDX-License-Identifier: Apache-2.0
// Player lock-step with a frame that times out (issue 11, item 6). A hand-written MCAP file (bytes
// laid out here from the MCAP specification, not by MPAR's writer; Image payloads from the
// hand-written test CDR) is played in lock-step into a small "pipeline" node of this test, which
// answers every trigger by its header stamp, except that it
// - withholds the answer of one frame until the player has timed out on it and played the next
//   frame, then sends it (late), and answers the next frame only after the player has reported
//   that late answer;
// - sends an answer with a stamp no frame has, and a second answer of an answered frame, each
//   before the real answer of a later frame.
// The player must wait for every frame's own answer: each trigger may arrive only after the
// previous frame's answer was sent (or, for the withheld frame, not before the player's
// timeout elapsed), and the player's status events must attribute every answer to its own stamp.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include <mpar/msgs/diagnostic_msgs/DiagnosticArray.hpp>
#include <mpar/msgs/sensor_msgs/Image.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>

#include "cdr.hpp"

namespace {

namespace rt = mpar::rt;
using namespace std::chrono_literals;

// MCAP records (specification: opcode u8, content length u64 LE, content), no chunks, no
// summary: the reader scans the data section.
class McapBytes {
 public:
  McapBytes() { magic(); }
  void header(const std::string& profile, const std::string& library) {
    std::vector<std::uint8_t> c;
    str(c, profile);
    str(c, library);
    record(0x01, c);
  }
  void schema(std::uint16_t id, const std::string& name, const std::string& encoding, const std::string& text) {
    std::vector<std::uint8_t> c;
    le(c, id, 2);
    str(c, name);
    str(c, encoding);
    str(c, text);  // bytes: u32 length + data, like a string
    record(0x03, c);
  }
  void channel(std::uint16_t id, std::uint16_t schema_id, const std::string& topic) {
    std::vector<std::uint8_t> c;
    le(c, id, 2);
    le(c, schema_id, 2);
    str(c, topic);
    str(c, "cdr");
    le(c, 0, 4);  // metadata: empty map (byte length 0)
    record(0x04, c);
  }
  void message(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns,
               const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> c;
    le(c, channel, 2);
    le(c, sequence, 4);
    le(c, log_time_ns, 8);
    le(c, log_time_ns, 8);  // publish time
    c.insert(c.end(), data.begin(), data.end());
    record(0x05, c);
  }
  /// DataEnd (CRC 0: not computed), Footer without a summary, closing magic.
  std::vector<std::uint8_t> finish() {
    std::vector<std::uint8_t> c;
    le(c, 0, 4);
    record(0x0F, c);
    c.clear();
    le(c, 0, 8);  // summary_start
    le(c, 0, 8);  // summary_offset_start
    le(c, 0, 4);  // summary_crc
    record(0x02, c);
    magic();
    return bytes_;
  }

 private:
  static void le(std::vector<std::uint8_t>& out, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  static void str(std::vector<std::uint8_t>& out, const std::string& s) {
    le(out, s.size(), 4);
    out.insert(out.end(), s.begin(), s.end());
  }
  void record(std::uint8_t op, const std::vector<std::uint8_t>& content) {
    bytes_.push_back(op);
    le(bytes_, content.size(), 8);
    bytes_.insert(bytes_.end(), content.begin(), content.end());
  }
  void magic() {
    const std::uint8_t m[] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
    bytes_.insert(bytes_.end(), m, m + sizeof m);
  }
  std::vector<std::uint8_t> bytes_;
};

// sensor_msgs/Image, 2x1 mono8, hand-written CDR.
std::vector<std::uint8_t> image_cdr(std::int64_t stamp_ns) {
  mpar::bag::testing::CdrWriter w;
  w.i32(static_cast<std::int32_t>(stamp_ns / 1000000000LL));
  w.u32(static_cast<std::uint32_t>(stamp_ns % 1000000000LL));
  w.string("camera_optical_frame");
  w.u32(1);  // height
  w.u32(2);  // width
  w.string("mono8");
  w.u8(0);   // is_bigendian
  w.u32(2);  // step
  w.bytes({10, 20});
  return w.data();
}

constexpr int kFrames = 9;
constexpr int kWithheld = 2;         // its answer comes late
constexpr int kUnknownBefore = 4;    // an unknown-stamp answer precedes this frame's answer
constexpr int kDuplicateBefore = 6;  // a second answer of the previous frame precedes this one's
constexpr std::int64_t kUnknownStamp = 42;
// Every other frame is answered within milliseconds; 2 s leaves room for a loaded 2-core machine
// and costs one such wait for the withheld frame.
constexpr double kTimeoutS = 2.0;

std::int64_t frame_stamp(int i) { return 1000000000000LL + i * 100000000LL + 3000000; }

const char* const kImageMsg =
    "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
    "uint32 step\nuint8[] data\n";

// One channel of `type` on `topic`; message i has log time log_times[i] and payload payloads[i].
void write_bag(const std::string& path, const std::string& type, const std::string& msg_text, const std::string& topic,
               const std::vector<std::uint64_t>& log_times, const std::vector<std::vector<std::uint8_t>>& payloads) {
  McapBytes m;
  m.header("ros2", "hand-written test bytes");
  m.schema(1, type, "ros2msg", msg_text);
  m.channel(1, 1, topic);
  for (std::size_t i = 0; i < log_times.size(); ++i)
    m.message(1, static_cast<std::uint32_t>(i), log_times[i], payloads[i]);
  const auto bytes = m.finish();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

struct Event {
  std::string kind;
  std::int64_t stamp = 0;
  std::map<std::string, std::string> values;
};

}  // namespace

TEST(PlayerLockstep, AFrameThatTimesOutDoesNotLetLateAnswersAcknowledgeLaterFrames) {
  const std::string bag = ::testing::TempDir() + "lockstep_" + std::to_string(getpid()) + ".mcap";
  {
    // Log times 7 ms after the header stamps, as a recorder's receive time would be: frames
    // are matched by header stamp, not log time.
    std::vector<std::uint64_t> log_times;
    std::vector<std::vector<std::uint8_t>> payloads;
    for (int i = 0; i < kFrames; ++i) {
      log_times.push_back(static_cast<std::uint64_t>(frame_stamp(i) + 7000000));
      payloads.push_back(image_cdr(frame_stamp(i)));
    }
    write_bag(bag, "sensor_msgs/msg/Image", kImageMsg, "/lockstep_test/camera/image_raw", log_times, payloads);
  }

  rt::NodeOptions o;
  o.name = "pipeline";
  o.namespace_ = "/lockstep_test";
  auto node = std::make_shared<rt::Node>(o);
  auto answer_pub = node->create_publisher<sensor_msgs::msg::Image>("answer", rt::QoS().keep_last(100));

  std::mutex m;
  std::condition_variable cv;
  std::vector<std::int64_t> triggers;                           // stamps, in arrival order
  std::vector<std::chrono::steady_clock::time_point> arrivals;  // when each trigger came
  std::set<std::int64_t> answered_sent;                         // stamps this node has answered
  std::vector<Event> events;                                    // the player's lock-step status events
  std::vector<std::string> violations;
  bool done = false;
  auto send = [&](std::int64_t stamp) {  // called with m held
    sensor_msgs::msg::Image a;
    a.header().stamp(rt::Time{stamp}.to_msg());
    a.header().frame_id("answer");
    answer_pub->publish(a);
  };
  auto seen = [&](const std::string& kind, std::int64_t stamp) {
    for (const auto& e : events) {
      if (e.kind == kind && e.stamp == stamp) return true;
    }
    return false;
  };

  auto trigger_sub = node->create_subscription<sensor_msgs::msg::Image>(
      "camera/image_raw", rt::QoS().keep_last(100), [&](const std::shared_ptr<const sensor_msgs::msg::Image>& img) {
        // The player's ack reader must know this writer before the first answer goes out.
        if (triggers.empty() && !answer_pub->wait_for_subscriptions(1, std::chrono::milliseconds(30000))) {
          std::lock_guard<std::mutex> l(m);
          violations.push_back("the player's ack subscription never matched");
        }
        std::lock_guard<std::mutex> l(m);
        const std::int64_t stamp = rt::Time::from_msg(img->header().stamp()).ns;
        const int j = static_cast<int>(triggers.size());
        triggers.push_back(stamp);
        arrivals.push_back(std::chrono::steady_clock::now());
        if (j > 0) {
          const std::int64_t previous = triggers[j - 1];
          if (j - 1 == kWithheld) {
            // The player publishes its timed_out event before this frame, but on another topic:
            // DDS orders samples per writer only, so the event may still be on its way. What the
            // player must do is wait out its timeout; the event itself is checked once done.
            const double gap_s = std::chrono::duration<double>(arrivals[j] - arrivals[j - 1]).count();
            if (gap_s < 0.5 * kTimeoutS)
              violations.push_back("frame " + std::to_string(j) + " came " + std::to_string(gap_s) +
                                   " s after the withheld frame, before the player's " + std::to_string(kTimeoutS) +
                                   " s timeout");
          } else if (!answered_sent.count(previous)) {
            violations.push_back("frame " + std::to_string(j) + " came before frame " + std::to_string(j - 1) +
                                 " was answered");
          }
        }
        if (j == kWithheld) return;  // withheld until after the timeout
        if (j == kWithheld + 1) {
          send(triggers[kWithheld]);  // late; this frame is answered once the player reported it
        } else if (j == kUnknownBefore) {
          send(kUnknownStamp);
        } else if (j == kDuplicateBefore) {
          send(triggers[j - 1]);
        } else {
          answered_sent.insert(stamp);
          send(stamp);
        }
      });
  auto status_sub = node->create_subscription<diagnostic_msgs::msg::DiagnosticArray>(
      "lockstep_status", rt::QoS().keep_last(100),
      [&](const std::shared_ptr<const diagnostic_msgs::msg::DiagnosticArray>& s) {
        std::lock_guard<std::mutex> l(m);
        Event e;
        e.stamp = rt::Time::from_msg(s->header().stamp()).ns;
        for (const auto& kv : s->status().at(0).values()) e.values[kv.key()] = kv.value();
        e.kind = e.values["event"];
        events.push_back(e);
        // The answer held back behind a late / unknown / duplicate one goes out once the player
        // has reported that one: from then on it must still be waiting for this frame.
        const int j = static_cast<int>(triggers.size()) - 1;
        const bool release = (e.kind == "late" && j == kWithheld + 1) || (e.kind == "unknown" && j == kUnknownBefore) ||
                             (e.kind == "duplicate" && j == kDuplicateBefore);
        if (release) {
          answered_sent.insert(triggers[j]);
          send(triggers[j]);
        }
        if (e.kind == "done") done = true;
        cv.notify_all();
      });

  rt::Executor executor(2);
  executor.add_node(node);
  executor.start();
  rt::NodeOptions po;
  po.name = "player";
  po.namespace_ = "/lockstep_test";
  po.parameter_overrides = {{"bag", "'" + bag + "'"},
                            {"wait_for_subscribers", "[/lockstep_test/camera/image_raw]"},
                            {"lockstep_trigger_topic", "/lockstep_test/camera/image_raw"},
                            {"lockstep_ack_topic", "/lockstep_test/answer"},
                            {"lockstep_status_topic", "/lockstep_test/lockstep_status"},
                            {"lockstep_timeout_s", std::to_string(kTimeoutS)},
                            {"shutdown_when_done", "false"}};
  const auto start = std::chrono::steady_clock::now();
  auto player = rt::make_component("mpar::bag::PlayerComponent", po);
  executor.add_node(player);
  {
    std::unique_lock<std::mutex> l(m);
    EXPECT_TRUE(cv.wait_for(l, 120s, [&] { return done; }))
        << "the player did not finish; " << events.size() << " events";
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  executor.stop();
  player.reset();
  std::remove(bag.c_str());

  std::lock_guard<std::mutex> l(m);
  EXPECT_TRUE(violations.empty()) << violations.front();
  ASSERT_EQ(triggers.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i)
    EXPECT_EQ(triggers[i], frame_stamp(i)) << "frame " << i << " carries its header stamp";

  // Every frame but the withheld one was acknowledged by its own stamp, in order.
  std::vector<std::int64_t> answers, expected;
  for (const auto& e : events) {
    if (e.kind == "answer") answers.push_back(e.stamp);
  }
  for (int i = 0; i < kFrames; ++i) {
    if (i != kWithheld) expected.push_back(frame_stamp(i));
  }
  EXPECT_EQ(answers, expected);
  std::map<std::string, int> kinds;
  for (const auto& e : events) ++kinds[e.kind];
  EXPECT_EQ(kinds["timed_out"], 1);
  EXPECT_EQ(kinds["late"], 1);
  EXPECT_EQ(kinds["unknown"], 1);
  EXPECT_EQ(kinds["duplicate"], 1);
  EXPECT_TRUE(seen("timed_out", frame_stamp(kWithheld)));
  EXPECT_TRUE(seen("late", frame_stamp(kWithheld))) << "the late answer is attributed to the withheld frame";
  EXPECT_TRUE(seen("unknown", kUnknownStamp));
  EXPECT_TRUE(seen("duplicate", frame_stamp(kDuplicateBefore - 1)));
  for (const auto& e : events) {
    if (e.kind != "late") continue;
    // When the late answer came, frames 0..kWithheld+1 were played, 0..kWithheld-1 answered:
    // the late answer acknowledged nothing.
    EXPECT_EQ(e.values.at("frames"), std::to_string(kWithheld + 2));
    EXPECT_EQ(e.values.at("answered"), std::to_string(kWithheld));
    EXPECT_EQ(e.values.at("timed_out"), "1");
    EXPECT_EQ(e.values.at("late"), "1");
  }
  const Event& last = events.back();
  EXPECT_EQ(last.kind, "done");
  EXPECT_EQ(last.values.at("frames"), std::to_string(kFrames));
  EXPECT_EQ(last.values.at("answered"), std::to_string(kFrames - 1));
  EXPECT_EQ(last.values.at("timed_out"), "1");
  EXPECT_EQ(last.values.at("late"), "1");
  EXPECT_EQ(last.values.at("duplicate"), "1");
  EXPECT_EQ(last.values.at("unknown"), "1");
  std::printf("%d frames in %.2f s of wall time (one %.1f s timeout)\n", kFrames, wall_s, kTimeoutS);
}

// Frames and answers are paired by header stamp: a trigger or ack type without a std_msgs/Header
// first is refused at start, naming the parameter, the type and the rule.
TEST(PlayerLockstep, TypesWithoutAHeaderFirstAreRefusedAtStart) {
  const std::string bag = ::testing::TempDir() + "lockstep_clock_" + std::to_string(getpid()) + ".mcap";
  mpar::bag::testing::CdrWriter clock;  // rosgraph_msgs/Clock: builtin_interfaces/Time only
  clock.i32(5);
  clock.u32(0);
  write_bag(bag, "rosgraph_msgs/msg/Clock", "builtin_interfaces/Time clock\n", "/lockstep_bad/clock", {5000000000ULL},
            {clock.data()});
  auto start = [&](const std::string& trigger, const std::string& ack_type) -> std::string {
    rt::NodeOptions po;
    po.name = "player";
    po.namespace_ = "/lockstep_bad";
    po.parameter_overrides = {{"bag", "'" + bag + "'"},
                              {"lockstep_trigger_topic", trigger},
                              {"lockstep_ack_topic", "/lockstep_bad/answer"},
                              {"lockstep_ack_type", ack_type},
                              {"shutdown_when_done", "false"}};
    try {
      rt::make_component("mpar::bag::PlayerComponent", po);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string trigger_error = start("/lockstep_bad/clock", "sensor_msgs/msg/Image");
  EXPECT_NE(
      trigger_error.find("lockstep_trigger_topic '/lockstep_bad/clock' has type 'rosgraph_msgs/msg/Clock': its first "
                         "field must be a std_msgs/Header"),
      std::string::npos)
      << trigger_error;
  const std::string ack_error = start("/lockstep_bad/image", "tf2_msgs/msg/TFMessage");
  EXPECT_NE(ack_error.find("lockstep_ack_type 'tf2_msgs/msg/TFMessage': its first field must be a std_msgs/Header"),
            std::string::npos)
      << ack_error;
  std::remove(bag.c_str());
}
