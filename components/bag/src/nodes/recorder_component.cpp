// recorder component: records topics (named, or every topic whose type the message table knows)
// into an MCAP bag in rosbag2's layout. Subscriptions follow discovery, with each writer's
// offered reliability and durability, so latched calibration is recorded too.
#include <algorithm>
#include <ctime>
#include <mutex>
#include <set>
#include <stdexcept>

#include <mpar/bag/msg_definitions.hpp>
#include <mpar/bag/recording.hpp>
#include <mpar/runtime/component.hpp>
#include <mpar/runtime/executor.hpp>
#include <mpar/runtime/names.hpp>

namespace mpar::bag {

namespace {

std::string default_output() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof(buf), "mpar_bag_%Y%m%d_%H%M%S.mcap", std::localtime(&t));
  return buf;
}

Compression compression_of(const std::string& name) {
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  return Compression::kNone;
}

QosProfile profile_of(const rt::QoS& q) {
  QosProfile p;
  p.reliability = q.reliability == rt::QoS::Reliability::kReliable ? QosProfile::Reliability::kReliable
                                                                   : QosProfile::Reliability::kBestEffort;
  p.durability = q.durability == rt::QoS::Durability::kTransientLocal ? QosProfile::Durability::kTransientLocal
                                                                     : QosProfile::Durability::kVolatile;
  p.depth = static_cast<uint32_t>(q.depth);
  return p;
}

}  // namespace

class RecorderComponent : public rt::Node {
 public:
  explicit RecorderComponent(const rt::NodeOptions& options) : rt::Node(options) {
    output_ = declare_parameter<std::string>("output", "");
    if (output_.empty()) output_ = default_output();
    for (const auto& t : declare_parameter<std::vector<std::string>>("topics", {})) {
      wanted_.insert(rt::resolve_topic_name(t, get_namespace(), name(), {}));
    }
    all_ = declare_parameter<bool>("all", false);
    WriterOptions w;
    w.compression = compression_of(declare_parameter<std::string>(
        "compression", "zstd", rt::ParameterDescriptor::one_of({"none", "zstd", "lz4"})));
    // zstd -3: 1280x720 bgr8 + 640x576 clouds at 30 Hz keep up on 2 cores with room to spare
    // (level 1 packs 12 % tighter but runs at the limit; see mpar_record_bench in the README).
    w.compression_level = declare_parameter<int>("compression_level", -3, rt::ParameterDescriptor::in_range(-7, 19));
    w.chunk_size_bytes = static_cast<uint64_t>(
        declare_parameter<int>("chunk_size_bytes", 4 << 20, rt::ParameterDescriptor::in_range(1024, 1 << 30)));
    // 0: the writer's thread compresses; more: zstd's own workers (zstd only).
    w.compression_threads = declare_parameter<int>("compression_threads", 0, rt::ParameterDescriptor::in_range(0, 16));
    w.background_thread = true;
    w.max_queued_chunks = 4;
    max_duration_s_ = declare_parameter<double>("max_duration_s", 0.0, rt::ParameterDescriptor::in_range(0.0, 1e7));
    max_messages_ = declare_parameter<int>("max_messages", 0, rt::ParameterDescriptor::in_range(0, 2147483647));
    const std::string stop_topic = declare_parameter<std::string>("stop_topic", "");
    if (!stop_topic.empty()) stop_topic_ = rt::resolve_topic_name(stop_topic, get_namespace(), name(), {});
    stop_count_ = declare_parameter<int>("stop_count", 0, rt::ParameterDescriptor::in_range(0, 2147483647));
    shutdown_when_done_ = declare_parameter<bool>("shutdown_when_done", true);
    const double progress_s = declare_parameter<double>("progress_interval_s", 1.0, rt::ParameterDescriptor::in_range(0.05, 3600.0));
    if (stop_topic_.empty() != (stop_count_ == 0)) {
      throw std::invalid_argument("node '" + fully_qualified_name() + "': stop_topic and stop_count go together");
    }
    if (wanted_.empty() && !all_) {
      throw std::invalid_argument("node '" + fully_qualified_name() + "': give 'topics' or set 'all: true'");
    }
    const Status s = recording_.open(output_, w);
    if (!s.ok()) throw std::runtime_error("recorder: cannot open '" + output_ + "': " + s.to_string());
    logger().info("recording to %s (%s)", output_.c_str(), all_ ? "all topics of known types" : "named topics");
    started_ns_ = rt::steady_now_ns();
    // rosbag2 polls the graph every 100 ms for new topics; so do we.
    discovery_timer_ = create_wall_timer(std::chrono::milliseconds(100), [this] { follow_discovery(); });
    progress_timer_ = create_wall_timer(std::chrono::nanoseconds(static_cast<std::int64_t>(progress_s * 1e9)), [this] {
      report();
      check_limits();
    });
    follow_discovery();
  }

  // Callbacks still running on other executor threads find the recording closed and return.
  ~RecorderComponent() override { finish(); }

 private:
  void follow_discovery() {
    for (const auto& t : context()->discovered_topics()) {
      if (!all_ && !wanted_.count(t.topic)) continue;
      if (subscribed_.count(t.topic) || skipped_.count(t.topic)) continue;
      if (!full_schema_text(t.ros_type)) {
        skipped_.insert(t.topic);
        logger().warn("not recording %s: type %s has no message definition here", t.topic.c_str(), t.ros_type.c_str());
        continue;
      }
      rt::QoS qos = t.offered;
      qos.keep_last(100);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (done_) return;
        const Status s = recording_.add_topic(t.topic, t.ros_type, {profile_of(t.offered)});
        if (!s.ok()) {
          skipped_.insert(t.topic);
          logger().error("not recording %s: %s", t.topic.c_str(), s.to_string().c_str());
          continue;
        }
      }
      const std::string topic = t.topic;
      auto sub = create_serialized_subscription(topic, t.ros_type, qos,
                                                [this, topic](const std::shared_ptr<const rt::SerializedMessage>& m) {
                                                  write(topic, *m);
                                                });
      std::lock_guard<std::mutex> lock(mutex_);
      subscriptions_.push_back(sub);
      subscribed_.insert(topic);
      logger().info("recording %s [%s]", topic.c_str(), t.ros_type.c_str());
    }
  }

  void write(const std::string& topic, const rt::SerializedMessage& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_) return;
    const auto t = static_cast<uint64_t>(now().ns);
    const Status s = recording_.write(topic, t, t, m.data.data(), m.data.size());
    if (!s.ok()) {
      ++failed_;
      if (failed_ == 1) logger().error("write to %s failed: %s", output_.c_str(), s.to_string().c_str());
      return;
    }
    ++messages_;
    bytes_ += m.data.size();
    if (max_messages_ > 0 && messages_ >= static_cast<std::uint64_t>(max_messages_)) finish_locked();
    if (!stop_topic_.empty() && topic == stop_topic_ && ++stop_seen_ >= static_cast<std::uint64_t>(stop_count_)) finish_locked();
  }

  void report() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_) return;
    // What is on disk survives a crash: `mpar_bag recover` gets every message of those chunks.
    logger().info("recording %s: %llu messages on %zu topics, %.1f MiB received; on disk: %u chunks, %llu messages",
                  output_.c_str(), static_cast<unsigned long long>(messages_), subscribed_.size(), bytes_ / 1048576.0,
                  recording_.writer().completed_chunks(),
                  static_cast<unsigned long long>(recording_.writer().completed_messages()));
  }

  void check_limits() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (max_duration_s_ > 0 && (rt::steady_now_ns() - started_ns_) * 1e-9 >= max_duration_s_) finish_locked();
  }

  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    finish_locked();
  }

  void finish_locked() {
    if (done_) return;
    done_ = true;
    const Status s = recording_.close();
    if (s.ok()) {
      logger().info("closed %s: %llu messages on %zu topics", output_.c_str(), static_cast<unsigned long long>(messages_),
                    subscribed_.size());
    } else {
      logger().error("closing %s failed: %s (run `mpar_bag recover` on it)", output_.c_str(), s.to_string().c_str());
    }
    if (failed_ > 0) logger().error("%llu messages could not be written", static_cast<unsigned long long>(failed_));
    if (shutdown_when_done_ && (max_messages_ > 0 || max_duration_s_ > 0 || stop_count_ > 0)) rt::request_shutdown();
  }

  std::string output_;
  std::set<std::string> wanted_;
  bool all_ = false;
  double max_duration_s_ = 0;
  int max_messages_ = 0;
  std::string stop_topic_;
  int stop_count_ = 0;
  std::uint64_t stop_seen_ = 0;
  bool shutdown_when_done_ = true;
  std::int64_t started_ns_ = 0;
  std::mutex mutex_;
  Recording recording_;
  bool done_ = false;
  std::uint64_t messages_ = 0, failed_ = 0, bytes_ = 0;
  std::set<std::string> subscribed_, skipped_;
  std::vector<std::shared_ptr<rt::SerializedSubscription>> subscriptions_;
  std::shared_ptr<rt::Timer> discovery_timer_, progress_timer_;
};

}  // namespace mpar::bag

MPAR_REGISTER_COMPONENT(mpar::bag::RecorderComponent)
