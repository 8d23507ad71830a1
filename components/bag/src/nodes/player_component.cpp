// player component: plays an MCAP bag (ours or rosbag2's) onto its topics with each channel's
// recorded QoS, in real time scaled by `rate`, from a start offset, filtered, looped, optionally
// publishing /clock; or in lock-step: after the messages of a trigger message's log time (one
// frame: image, depth, tf, ... in any order), wait until the pipeline under test has answered
// on an acknowledgement topic.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <mpar/bag/qos.hpp>
#include <mpar/bag/reader.hpp>
#include <mpar/msgs/rosgraph_msgs/Clock.hpp>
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

}  // namespace

class PlayerComponent : public rt::Node {
 public:
  explicit PlayerComponent(const rt::NodeOptions& options) : rt::Node(options) {
    path_ = declare_parameter<std::string>("bag", "");
    rate_ = declare_parameter<double>("rate", 1.0, rt::ParameterDescriptor::in_range(1e-3, 1e3));
    loop_ = declare_parameter<bool>("loop", false);
    start_offset_s_ = declare_parameter<double>("start_offset_s", 0.0, rt::ParameterDescriptor::in_range(0.0, 1e9));
    const auto topics = declare_parameter<std::vector<std::string>>("topics", {});
    publish_clock_ = declare_parameter<bool>("publish_clock", false);
    const auto wait_topics = declare_parameter<std::vector<std::string>>("wait_for_subscribers", {});
    const double wait_s = declare_parameter<double>("wait_for_subscribers_timeout_s", 10.0, rt::ParameterDescriptor::in_range(0.0, 3600.0));
    trigger_topic_ = declare_parameter<std::string>("lockstep_trigger_topic", "");
    const std::string ack_topic = declare_parameter<std::string>("lockstep_ack_topic", "");
    const std::string ack_type = declare_parameter<std::string>("lockstep_ack_type", "sensor_msgs/msg/Image");
    lockstep_timeout_s_ = declare_parameter<double>("lockstep_timeout_s", 5.0, rt::ParameterDescriptor::in_range(0.01, 600.0));
    shutdown_when_done_ = declare_parameter<bool>("shutdown_when_done", true);
    progress_s_ = declare_parameter<double>("progress_interval_s", 1.0, rt::ParameterDescriptor::in_range(0.05, 3600.0));
    if (path_.empty()) throw std::invalid_argument("node '" + fully_qualified_name() + "': parameter 'bag' is required");
    if (trigger_topic_.empty() != ack_topic.empty()) {
      throw std::invalid_argument("node '" + fully_qualified_name() +
                                  "': lockstep_trigger_topic and lockstep_ack_topic go together");
    }
    const Status s = reader_.open(path_);
    if (!s.ok()) throw std::runtime_error("player: cannot play '" + path_ + "': " + s.to_string());
    if (!reader_.indexed()) {
      logger().warn("%s has no usable summary (%s); reading it linearly", path_.c_str(), reader_.summary_status().to_string().c_str());
    }

    std::set<std::string> wanted;
    for (const auto& t : topics) wanted.insert(rt::resolve_topic_name(t, "/", name(), {}));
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
    if (publishers_.empty()) throw std::runtime_error("player: '" + path_ + "' has no playable topic" +
                                                      (wanted.empty() ? std::string() : " among those asked for"));
    if (publish_clock_) clock_pub_ = create_publisher<rosgraph_msgs::msg::Clock>("/clock", rt::QoS().keep_last(10));
    if (!ack_topic.empty()) {
      ack_sub_ = create_serialized_subscription(ack_topic, ack_type, rt::QoS().keep_last(100),
                                                [this](const std::shared_ptr<const rt::SerializedMessage>&) {
                                                  std::lock_guard<std::mutex> lock(mutex_);
                                                  ++acks_;
                                                  cv_.notify_all();
                                                });
    }
    const auto& st = reader_.statistics();
    first_ns_ = st.message_start_time;
    filter_.start_time_ns = first_ns_ + static_cast<uint64_t>(start_offset_s_ * 1e9);
    duration_s_ = (st.message_end_time - st.message_start_time) * 1e-9;
    for (const auto& t : wait_topics) {
      auto it = publishers_.find(rt::resolve_topic_name(t, "/", name(), {}));
      if (it == publishers_.end()) throw std::invalid_argument("player: wait_for_subscribers topic '" + t + "' is not played");
      wait_for_.push_back(it->second);
    }
    wait_s_ = wait_s;
    logger().info("playing %s: %zu topics, %.1f s at rate %.2f%s", path_.c_str(), publishers_.size(), duration_s_, rate_,
                  trigger_topic_.empty() ? "" : " (lock-step)");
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
    if (ack_sub_ && !ack_sub_->wait_for_publishers(1, std::chrono::milliseconds(static_cast<std::int64_t>(wait_s_ * 1e3)))) {
      logger().warn("no publisher on the ack topic %s after %.1f s; playing anyway", ack_sub_->topic().c_str(), wait_s_);
    }
    std::uint64_t played = 0, triggers = 0;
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
      const Status s = reader_.read_messages(filter_, [&](const MessageView& m) {
        const std::string& topic = m.channel->topic;
        if (trigger_topic_.empty()) {
          // Real time scaled by the rate, from the first message played.
          const auto due = wall_start + static_cast<std::int64_t>((m.log_time_ns - filter_.start_time_ns) / rate_);
          std::unique_lock<std::mutex> lock(mutex_);
          cv_.wait_for(lock, std::chrono::nanoseconds(std::max<std::int64_t>(0, due - rt::steady_now_ns())),
                       [&] { return stop_; });
        }
        if (stopped()) return false;
        if (frame_open && m.log_time_ns != frame_time) {
          wait_for_ack(triggers);
          frame_open = false;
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
        if (!trigger_topic_.empty() && topic == resolved_trigger()) {
          ++triggers;
          frame_open = true;
          frame_time = m.log_time_ns;
        }
        if (rt::steady_now_ns() >= next_progress) {
          next_progress += static_cast<std::int64_t>(progress_s_ * 1e9);
          logger().info("playing %s: %.1f / %.1f s, %llu messages", path_.c_str(), (m.log_time_ns - first_ns_) * 1e-9,
                        duration_s_, static_cast<unsigned long long>(played));
        }
        return !stopped();
      });
      if (frame_open) {
        wait_for_ack(triggers);
        frame_open = false;
      }
      if (!s.ok()) {
        logger().error("reading %s failed: %s", path_.c_str(), s.to_string().c_str());
        break;
      }
    } while (loop_ && !stopped());
    // Reliable samples still in flight (or a latched one a late reader is still fetching) would
    // be lost with this process: wait for every reader's acknowledgment first (bounded).
    for (const auto& [topic, pub] : publishers_) {
      if (!pub->wait_for_acknowledgments(std::chrono::seconds(5))) {
        logger().warn("%s: not every subscriber acknowledged within 5 s", topic.c_str());
      }
    }
    logger().info("played %llu messages from %s", static_cast<unsigned long long>(played), path_.c_str());
    if (shutdown_when_done_ && !stopped()) rt::request_shutdown();
  }

  void wait_for_ack(std::uint64_t triggers) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::milliseconds(static_cast<std::int64_t>(lockstep_timeout_s_ * 1e3)),
                      [&] { return stop_ || acks_ >= triggers; })) {
      logger().warn("lock-step: no answer on the ack topic for trigger %llu within %.1f s; going on",
                    static_cast<unsigned long long>(triggers), lockstep_timeout_s_);
      acks_ = triggers;
    }
  }

  const std::string& resolved_trigger() {
    if (resolved_trigger_.empty()) resolved_trigger_ = rt::resolve_topic_name(trigger_topic_, "/", name(), {});
    return resolved_trigger_;
  }

  bool stopped() {
    std::lock_guard<std::mutex> lock(mutex_);
    return stop_;
  }

  std::string path_;
  double rate_ = 1.0;
  bool loop_ = false;
  double start_offset_s_ = 0;
  bool publish_clock_ = false;
  std::string trigger_topic_, resolved_trigger_;
  double lockstep_timeout_s_ = 5.0;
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
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t acks_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace mpar::bag

MPAR_REGISTER_COMPONENT(mpar::bag::PlayerComponent)
