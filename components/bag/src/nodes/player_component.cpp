// SPDX-License-Identifier: Apache-2.0
// player component: plays an MCAP bag (ours or rosbag2's) onto its topics with each channel's
// recorded QoS, in real time scaled by `rate`, from a start offset, filtered, looped, optionally
// publishing /clock; or in lock-step: after the messages of a trigger message's log time (one
// frame: image, depth, tf, ... in any order), wait until the pipeline under test has answered
// that frame on an acknowledgement topic. Answers are matched to frames by header stamp
// (LockstepBook), so an answer that comes after its frame timed out is counted as late and
// never stands in for a later frame's answer.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <mpar/bag/lockstep.hpp>
#include <mpar/bag/msg_definitions.hpp>
#include <mpar/bag/node_settings.hpp>
#include <mpar/bag/qos.hpp>
#include <mpar/bag/reader.hpp>
#include <mpar/msgs/diagnostic_msgs/DiagnosticArray.hpp>
#include <mpar/msgs/rosgraph_msgs/Clock.hpp>
#include <mpar/node_common/settings_parameters.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/runtime/names.hpp>

namespace mpar::bag {

namespace {

rt::QoS qos_of(const Channel& c) {
  rt::QoS q = rt::QoS().keep_last(100);
  auto it = c.metadata.find("offered_qos_profiles");
  if (it == c.metadata.end()) return q;
  const auto profiles = qos_profiles_from_yaml(it->second);
  if (profiles.empty()) return q;
  if (profiles[0].reliability == QosProfile::Reliability::kBestEffort) q.best_effort();
  if (profiles[0].durability == QosProfile::Durability::kTransientLocal) {
    q.durability = rt::QoS::Durability::kTransientLocal;
    q.keep_last(std::max<std::size_t>(profiles[0].depth, 1));
  }
  return q;
}

// At most one log line per second for a recurring condition; the lines in between are counted
// and reported with the next one.
class RateLimit {
 public:
  /// True when a line may be written now; `suppressed` is then the number held back since.
  bool allow(std::uint64_t& suppressed) {
    const std::int64_t now = rt::steady_now_ns();
    if (now < next_ns_) {
      ++held_;
      return false;
    }
    next_ns_ = now + 1000000000LL;
    suppressed = held_;
    held_ = 0;
    return true;
  }

 private:
  std::int64_t next_ns_ = 0;
  std::uint64_t held_ = 0;
};

}  // namespace

class PlayerComponent : public rt::Node {
 public:
  explicit PlayerComponent(const rt::NodeOptions& options) : rt::Node(options), settings_(*this, player_parameters()) {
    const PlayerSettings settings = settings_.current();
    path_ = settings.bag;
    trigger_topic_ = settings.lockstep_trigger_topic;
    const std::string& ack_topic = settings.lockstep_ack_topic;
    const std::string& status_topic = settings.lockstep_status_topic;
    shutdown_when_done_ = settings.shutdown_when_done;
    progress_s_ = settings.progress_interval_s;
    clock_ = PlaybackClock(settings.rate);
    loop_ = settings.loop;
    lockstep_timeout_s_ = settings.lockstep_timeout_s;
    // rate, loop and lockstep_timeout_s change while playing (live() in the table): the player
    // thread reads them under mutex_, and a waiting message is rescheduled at the new rate.
    settings_.on_change([this](const PlayerSettings& s) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        clock_.set_rate(s.rate, rt::steady_now_ns());
        loop_ = s.loop;
        lockstep_timeout_s_ = s.lockstep_timeout_s;
      }
      cv_.notify_all();
    });
    const Status s = reader_.open(path_);
    if (!s.ok()) throw std::runtime_error("player: cannot play '" + path_ + "': " + s.to_string());
    if (!reader_.indexed()) {
      logger().warn("%s has no usable summary (%s); reading it linearly", path_.c_str(),
                    reader_.summary_status().to_string().c_str());
    }

    std::set<std::string> wanted;
    for (const auto& t : settings.topics) wanted.insert(rt::resolve_topic_name(t, "/", name(), {}));
    for (const auto& [id, c] : reader_.channels()) {
      if (!wanted.empty() && !wanted.count(c.topic)) continue;
      const auto schema = reader_.schemas().find(c.schema_id);
      if (c.message_encoding != "cdr" || schema == reader_.schemas().end()) {
        logger().warn("not playing %s: message encoding '%s' or its schema is not playable", c.topic.c_str(),
                      c.message_encoding.c_str());
        continue;
      }
      const rt::QoS qos = qos_of(c);
      publishers_[c.topic] = create_serialized_publisher(c.topic, schema->second.name, qos);
      // Latched topics (calibration, tf_static) describe state valid from the start: they are
      // published before the timeline, so that the first frames already find them.
      (qos.durability == rt::QoS::Durability::kTransientLocal ? latched_.topics : filter_.topics).push_back(c.topic);
    }
    if (filter_.topics.empty()) filter_.topics.push_back("");  // an empty list would mean every topic
    if (publishers_.empty())
      throw std::runtime_error("player: '" + path_ + "' has no playable topic" +
                               (wanted.empty() ? std::string() : " among those asked for"));
    if (settings.publish_clock)
      clock_pub_ = create_publisher<rosgraph_msgs::msg::Clock>("/clock", rt::QoS().keep_last(10));
    if (!ack_topic.empty()) {
      check_lockstep_types(settings.lockstep_ack_type);
      if (!status_topic.empty()) {
        status_pub_ = create_publisher<diagnostic_msgs::msg::DiagnosticArray>(status_topic, rt::QoS().keep_last(100));
      }
      ack_sub_ = create_serialized_subscription(
          ack_topic, settings.lockstep_ack_type, rt::QoS().keep_last(100),
          [this](const std::shared_ptr<const rt::SerializedMessage>& msg) { on_ack(*msg); });
    }
    const auto& st = reader_.statistics();
    first_ns_ = st.message_start_time;
    filter_.start_time_ns = first_ns_ + static_cast<uint64_t>(settings.start_offset_s * 1e9);
    duration_s_ = (st.message_end_time - st.message_start_time) * 1e-9;
    for (const auto& t : settings.wait_for_subscribers) {
      auto it = publishers_.find(rt::resolve_topic_name(t, "/", name(), {}));
      if (it == publishers_.end())
        throw std::invalid_argument("player: wait_for_subscribers topic '" + t + "' is not played");
      wait_for_.push_back(it->second);
    }
    wait_s_ = settings.wait_for_subscribers_timeout_s;
    logger().info("playing %s: %zu topics, %.1f s at rate %.2f%s", path_.c_str(), publishers_.size(), duration_s_,
                  settings.rate, trigger_topic_.empty() ? "" : " (lock-step)");
    thread_ = std::thread([this] { play(); });
  }

  ~PlayerComponent() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void play() {
    for (const auto& p : wait_for_) {
      if (!p->wait_for_subscriptions(1, std::chrono::milliseconds(static_cast<std::int64_t>(wait_s_ * 1e3)))) {
        logger().warn("no subscriber on %s after %.1f s; playing anyway", p->topic().c_str(), wait_s_);
      }
    }
    // Lock-step: the first frame's answer is lost if its publisher does not write to us yet.
    if (ack_sub_ &&
        !ack_sub_->wait_for_publishers(1, std::chrono::milliseconds(static_cast<std::int64_t>(wait_s_ * 1e3)))) {
      logger().warn("no publisher on the ack topic %s after %.1f s; playing anyway", ack_sub_->topic().c_str(),
                    wait_s_);
    }
    std::uint64_t played = 0;
    // Lock-step: a trigger was played and its frame's other messages (same log time) follow.
    bool frame_open = false;
    std::uint64_t frame_time = 0;
    if (!latched_.topics.empty()) {
      const Status s = reader_.read_messages(latched_, [&](const MessageView& m) {
        auto msg = std::make_shared<rt::SerializedMessage>();
        msg->data.assign(m.data, m.data + m.size);
        publishers_.at(m.channel->topic)->publish(std::move(msg));
        ++played;
        return !stopped();
      });
      if (!s.ok()) logger().error("reading %s failed: %s", path_.c_str(), s.to_string().c_str());
    }
    do {
      const std::int64_t wall_start = rt::steady_now_ns();
      std::int64_t next_progress = wall_start;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        clock_.start(wall_start, filter_.start_time_ns);
      }
      const Status s = reader_.read_messages(filter_, [&](const MessageView& m) {
        const std::string& topic = m.channel->topic;
        if (trigger_topic_.empty()) {
          // Real time scaled by the rate, from the first message played; a rate change wakes
          // the wait and the due time is computed again.
          std::unique_lock<std::mutex> lock(mutex_);
          while (!stop_) {
            const std::int64_t wait_ns = clock_.due_wall_ns(m.log_time_ns) - rt::steady_now_ns();
            if (wait_ns <= 0) break;
            cv_.wait_for(lock, std::chrono::nanoseconds(wait_ns));
          }
        }
        if (stopped()) return false;
        if (frame_open && m.log_time_ns != frame_time) {
          wait_for_ack();
          frame_open = false;
        }
        // The frame is entered in the book before its trigger goes out: the answer may come back
        // before publish() returns.
        if (!trigger_topic_.empty() && topic == resolved_trigger()) {
          const auto stamp = header_stamp_ns(m.data, m.size);
          if (stamp) {
            {
              std::lock_guard<std::mutex> lock(mutex_);
              book_.frame_played(*stamp);
            }
            frame_open = true;
            frame_time = m.log_time_ns;
          } else if (std::uint64_t held = 0; allow_unstamped_log(held)) {
            logger().warn(
                "lock-step: trigger on %s at log time %llu has no readable header stamp (CDR, "
                "std_msgs/Header first); not waiting for its answer (%llu more since the last line)",
                topic.c_str(), static_cast<unsigned long long>(m.log_time_ns), static_cast<unsigned long long>(held));
          }
        }
        if (clock_pub_) {
          rosgraph_msgs::msg::Clock c;
          c.clock(rt::Time{static_cast<std::int64_t>(m.log_time_ns)}.to_msg());
          clock_pub_->publish(c);
        }
        auto msg = std::make_shared<rt::SerializedMessage>();
        msg->data.assign(m.data, m.data + m.size);
        publishers_.at(topic)->publish(std::move(msg));
        ++played;
        if (rt::steady_now_ns() >= next_progress) {
          next_progress += static_cast<std::int64_t>(progress_s_ * 1e9);
          logger().info("playing %s: %.1f / %.1f s, %llu messages", path_.c_str(), (m.log_time_ns - first_ns_) * 1e-9,
                        duration_s_, static_cast<unsigned long long>(played));
        }
        return !stopped();
      });
      if (frame_open) {
        wait_for_ack();
        frame_open = false;
      }
      if (!s.ok()) {
        logger().error("reading %s failed: %s", path_.c_str(), s.to_string().c_str());
        break;
      }
    } while (looping() && !stopped());
    // Reliable samples still in flight (or a latched one a late reader is still fetching) would
    // be lost with this process: wait for every reader's acknowledgment first (bounded).
    for (const auto& [topic, pub] : publishers_) {
      if (!pub->wait_for_acknowledgments(std::chrono::seconds(5))) {
        logger().warn("%s: not every subscriber acknowledged within 5 s", topic.c_str());
      }
    }
    logger().info("played %llu messages from %s", static_cast<unsigned long long>(played), path_.c_str());
    if (ack_sub_) {
      LockstepBook::Counts c;
      bool waiting = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        c = book_.counts();
        waiting = !book_.done_waiting();
      }
      logger().info(
          "lock-step: %llu frames, %llu answered, %llu timed out%s; answers late %llu, duplicate %llu, "
          "unknown stamp %llu",
          static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.answered),
          static_cast<unsigned long long>(c.timed_out), waiting ? ", the last one still waited for at stop" : "",
          static_cast<unsigned long long>(c.late), static_cast<unsigned long long>(c.duplicate),
          static_cast<unsigned long long>(c.unknown));
      publish_status("done", 0, c);
    }
    if (shutdown_when_done_ && !stopped()) rt::request_shutdown();
  }

  // Both types must begin with a std_msgs/Header, whose stamp pairs an answer with its frame.
  void check_lockstep_types(const std::string& ack_type) {
    const std::string rule = "its first field must be a std_msgs/Header (answers are matched to frames by stamp)";
    for (const auto& [id, c] : reader_.channels()) {
      if (c.topic != resolved_trigger()) continue;
      const auto schema = reader_.schemas().find(c.schema_id);
      if (schema == reader_.schemas().end() || schema->second.encoding != "ros2msg") continue;
      if (!first_field_is_header(schema->second.data)) {
        throw std::invalid_argument("node '" + fully_qualified_name() + "': lockstep_trigger_topic '" + c.topic +
                                    "' has type '" + schema->second.name + "': " + rule);
      }
    }
    const auto text = msg_text(ack_type);
    if (!text) {
      logger().warn(
          "lock-step: ack type '%s' is not in MPAR's message table; assuming it starts with a std_msgs/Header",
          ack_type.c_str());
    } else if (!first_field_is_header(*text)) {
      throw std::invalid_argument("node '" + fully_qualified_name() + "': lockstep_ack_type '" + ack_type +
                                  "': " + rule);
    }
  }

  void on_ack(const rt::SerializedMessage& msg) {
    const auto stamp = header_stamp_ns(msg.data.data(), msg.data.size());
    if (!stamp) {
      if (std::uint64_t held = 0; allow_unstamped_log(held)) {
        logger().warn(
            "lock-step: answer on %s without a readable header stamp (%zu bytes); ignored "
            "(%llu more since the last line)",
            ack_sub_->topic().c_str(), msg.data.size(), static_cast<unsigned long long>(held));
      }
      return;
    }
    AckKind kind;
    LockstepBook::Counts counts;
    bool log = false;
    std::uint64_t held = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      kind = book_.on_ack(*stamp);
      counts = book_.counts();
      if (kind != AckKind::kAnswer) log = ack_log_[static_cast<int>(kind)].allow(held);
    }
    if (log) {
      logger().warn(
          "lock-step: %s answer for stamp %lld ns on %s (%s; %llu late, %llu duplicate, %llu unknown so "
          "far; %llu lines held back)",
          to_string(kind), static_cast<long long>(*stamp), ack_sub_->topic().c_str(),
          kind == AckKind::kLate ? "its frame had timed out; it acknowledges no other frame"
                                 : "it acknowledges no frame",
          static_cast<unsigned long long>(counts.late), static_cast<unsigned long long>(counts.duplicate),
          static_cast<unsigned long long>(counts.unknown), static_cast<unsigned long long>(held));
    }
    // The status goes out before the player thread is woken, so that status events keep the
    // order of the frames.
    publish_status(to_string(kind), *stamp, counts);
    if (kind == AckKind::kAnswer) cv_.notify_all();
  }

  bool allow_unstamped_log(std::uint64_t& held) {
    std::lock_guard<std::mutex> lock(mutex_);
    return unstamped_log_.allow(held);
  }

  void wait_for_ack() {
    std::unique_lock<std::mutex> lock(mutex_);
    const double timeout_s = lockstep_timeout_s_;  // a live change applies from the next frame
    if (cv_.wait_for(lock, std::chrono::milliseconds(static_cast<std::int64_t>(timeout_s * 1e3)),
                     [&] { return stop_ || book_.done_waiting(); })) {
      return;
    }
    const std::int64_t stamp = book_.pending_stamp().value_or(0);
    book_.timed_out();
    const LockstepBook::Counts counts = book_.counts();
    lock.unlock();
    logger().warn(
        "lock-step: no answer on the ack topic for the frame stamped %lld ns within %.2f s; going on "
        "(%llu of %llu frames timed out)",
        static_cast<long long>(stamp), timeout_s, static_cast<unsigned long long>(counts.timed_out),
        static_cast<unsigned long long>(counts.frames));
    publish_status("timed_out", stamp, counts);
  }

  // One DiagnosticArray per lock-step event on lockstep_status_topic (if set): what happened, to
  // which stamp (also in the header), and the counts so far. For test harnesses and monitors.
  void publish_status(const std::string& event, std::int64_t stamp_ns, const LockstepBook::Counts& c) {
    if (!status_pub_) return;
    diagnostic_msgs::msg::DiagnosticArray out;
    out.header().stamp(rt::Time{stamp_ns}.to_msg());
    diagnostic_msgs::msg::DiagnosticStatus st;
    namespace level = diagnostic_msgs::msg::DiagnosticStatus_Constants;
    st.level(event == "answer" || event == "done" ? level::OK : level::WARN);
    st.name(fully_qualified_name() + ": lock-step");
    st.message(event);
    auto kv = [&](const std::string& key, const std::string& value) {
      diagnostic_msgs::msg::KeyValue v;
      v.key(key);
      v.value(value);
      st.values().push_back(v);
    };
    kv("event", event);
    kv("stamp_ns", std::to_string(stamp_ns));
    kv("frames", std::to_string(c.frames));
    kv("answered", std::to_string(c.answered));
    kv("timed_out", std::to_string(c.timed_out));
    kv("late", std::to_string(c.late));
    kv("duplicate", std::to_string(c.duplicate));
    kv("unknown", std::to_string(c.unknown));
    out.status().push_back(st);
    status_pub_->publish(out);
  }

  const std::string& resolved_trigger() {
    if (resolved_trigger_.empty()) resolved_trigger_ = rt::resolve_topic_name(trigger_topic_, "/", name(), {});
    return resolved_trigger_;
  }

  bool stopped() {
    std::lock_guard<std::mutex> lock(mutex_);
    return stop_;
  }

  bool looping() {
    std::lock_guard<std::mutex> lock(mutex_);
    return loop_;
  }

  node_common::SettingsParameters<PlayerSettings> settings_;
  std::string path_;
  std::string trigger_topic_, resolved_trigger_;
  bool shutdown_when_done_ = true;
  double progress_s_ = 1.0;
  double wait_s_ = 10.0;
  McapReader reader_;
  ReadFilter filter_;   // the timeline
  ReadFilter latched_;  // transient-local topics, played first
  uint64_t first_ns_ = 0;
  double duration_s_ = 0;
  std::map<std::string, std::shared_ptr<rt::SerializedPublisher>> publishers_;
  std::vector<std::shared_ptr<rt::SerializedPublisher>> wait_for_;
  std::shared_ptr<rt::Publisher<rosgraph_msgs::msg::Clock>> clock_pub_;
  std::shared_ptr<rt::SerializedSubscription> ack_sub_;
  std::shared_ptr<rt::Publisher<diagnostic_msgs::msg::DiagnosticArray>> status_pub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  PlaybackClock clock_;              // guarded by mutex_
  bool loop_ = false;                // guarded by mutex_
  double lockstep_timeout_s_ = 5.0;  // guarded by mutex_
  LockstepBook book_;                // guarded by mutex_
  RateLimit ack_log_[4];             // per AckKind (kAnswer unused); guarded by mutex_
  RateLimit unstamped_log_;          // guarded by mutex_
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace mpar::bag

MPAR_REGISTER_COMPONENT(mpar::bag::PlayerComponent)
