// SPDX-License-Identifier: Apache-2.0
// recorder component: records topics (named, or every topic whose type the message table knows)
// into an MCAP bag in rosbag2's layout. Subscriptions follow discovery, with each writer's
// offered reliability and durability, so latched calibration is recorded too.
#include <algorithm>
#include <ctime>
#include <mutex>
#include <set>
#include <stdexcept>

#include <mpar/bag/msg_definitions.hpp>
#include <mpar/bag/node_settings.hpp>
#include <mpar/bag/recording.hpp>
#include <mpar/node_common/settings_parameters.hpp>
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
  explicit RecorderComponent(const rt::NodeOptions& options)
      : rt::Node(options), settings_(*this, recorder_parameters()), limits_(settings_.current()) {
    // The limits change while recording (live() in the table), under the mutex that write()
    // and the progress timer check them under; everything else needs a new recording.
    settings_.on_change([this](const RecorderSettings& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      limits_ = s;
    });
    const RecorderSettings settings = settings_.current();
    output_ = settings.output.empty() ? default_output() : settings.output;
    for (const auto& t : settings.topics) wanted_.insert(rt::resolve_topic_name(t, get_namespace(), name(), {}));
    all_ = settings.all;
    if (!settings.stop_topic.empty())
      stop_topic_ = rt::resolve_topic_name(settings.stop_topic, get_namespace(), name(), {});
    const WriterOptions w = settings.writer_options();
    const Status s = recording_.open(output_, w);
    if (!s.ok()) throw std::runtime_error("recorder: cannot open '" + output_ + "': " + s.to_string());
    logger().info("recording to %s (%s)", output_.c_str(), all_ ? "all topics of known types" : "named topics");
    started_ns_ = rt::steady_now_ns();
    // rosbag2 polls the graph every 100 ms for new topics; so do we.
    discovery_timer_ = create_wall_timer(std::chrono::milliseconds(100), [this] { follow_discovery(); });
    progress_timer_ = create_wall_timer(
        std::chrono::nanoseconds(static_cast<std::int64_t>(settings.progress_interval_s * 1e9)), [this] {
          report();
          check_limits();
        });
    follow_discovery();
  }

  // Callbacks still running on other executor threads find the recording closed and return.
  ~RecorderComponent() override {
    std::lock_guard<std::mutex> lock(mutex_);
    finish_locked(false);
  }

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
      auto sub = create_serialized_subscription(
          topic, t.ros_type, qos,
          [this, topic](const std::shared_ptr<const rt::SerializedMessage>& m) { write(topic, *m); });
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
    if (!stop_topic_.empty() && topic == stop_topic_) ++stop_seen_;
    if (recording_limit_reached(limits_, elapsed_s(), messages_, stop_seen_)) finish_locked(true);
  }

  double elapsed_s() const { return static_cast<double>(rt::steady_now_ns() - started_ns_) * 1e-9; }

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
    if (recording_limit_reached(limits_, elapsed_s(), messages_, stop_seen_)) finish_locked(true);
  }

  // `by_limit`: a limit closed the bag (then the process may be asked to exit), not the
  // destructor.
  void finish_locked(bool by_limit) {
    if (done_) return;
    done_ = true;
    const Status s = recording_.close();
    if (s.ok()) {
      logger().info("closed %s: %llu messages on %zu topics", output_.c_str(),
                    static_cast<unsigned long long>(messages_), subscribed_.size());
    } else {
      logger().error("closing %s failed: %s (run `mpar_bag recover` on it)", output_.c_str(), s.to_string().c_str());
    }
    if (failed_ > 0) logger().error("%llu messages could not be written", static_cast<unsigned long long>(failed_));
    if (by_limit && limits_.shutdown_when_done && recording_limited(limits_)) rt::request_shutdown();
  }

  node_common::SettingsParameters<RecorderSettings> settings_;
  std::string output_;
  std::set<std::string> wanted_;
  bool all_ = false;
  std::string stop_topic_;  // resolved
  std::uint64_t stop_seen_ = 0;
  std::int64_t started_ns_ = 0;
  std::mutex mutex_;
  RecorderSettings limits_;  // the settings now (live limits applied); guarded by mutex_
  Recording recording_;
  bool done_ = false;
  std::uint64_t messages_ = 0, failed_ = 0, bytes_ = 0;
  std::set<std::string> subscribed_, skipped_;
  std::vector<std::shared_ptr<rt::SerializedSubscription>> subscriptions_;
  std::shared_ptr<rt::Timer> discovery_timer_, progress_timer_;
};

}  // namespace mpar::bag

MPAR_REGISTER_COMPONENT(mpar::bag::RecorderComponent)
