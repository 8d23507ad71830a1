// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/context.hpp"

#include "deferred_work.hpp"

#include <condition_variable>
#include <cstdlib>
#include <stdexcept>

#include <unistd.h>

#include "mpar/runtime/serialized_message.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace mpar::rt {
namespace dds = eprosima::fastdds::dds;

namespace {

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : fallback;
}

}  // namespace

ContextConfig ContextConfig::from_environment() {
  ContextConfig c;
  const std::string domain = env_or("ROS_DOMAIN_ID", "0");
  char* end = nullptr;
  const long id = std::strtol(domain.c_str(), &end, 10);
  if (end == domain.c_str() || *end != '\0' || id < 0 || id > 232) {
    throw std::invalid_argument("ROS_DOMAIN_ID='" + domain + "': must be an integer in 0..232");
  }
  c.domain_id = static_cast<int>(id);

  const std::string range = env_or("ROS_AUTOMATIC_DISCOVERY_RANGE", "");
  if (range == "LOCALHOST") {
    c.localhost_only = true;
  } else if (range.empty() || range == "SUBNET" || range == "SYSTEM_DEFAULT") {
    c.localhost_only = false;
  } else {
    throw std::invalid_argument("ROS_AUTOMATIC_DISCOVERY_RANGE='" + range +
                                "': supported values are LOCALHOST, SUBNET, SYSTEM_DEFAULT");
  }
  if (env_or("ROS_LOCALHOST_ONLY", "0") == "1") c.localhost_only = true;

  const std::string transport = env_or("MPAR_TRANSPORT", "default");
  if (transport == "default" || transport == "shm") {
    c.transport = Transport::kShmAndUdp;
  } else if (transport == "udp") {
    c.transport = Transport::kUdpOnly;
  } else {
    throw std::invalid_argument("MPAR_TRANSPORT='" + transport + "': supported values are default, udp");
  }
  char host[64] = {0};
  gethostname(host, sizeof(host) - 1);
  c.participant_name = "mpar/" + std::string(host) + "/" + std::to_string(getpid());
  return c;
}

// Tracks the writers discovery reports, by GUID, so that removals are exact.
class Context::DiscoveryListener : public dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    const auto& d = info.info;
    std::lock_guard<std::mutex> lock(mutex_);
    ++generation_;
    changed_.notify_all();
    if (info.status == Status::REMOVED_WRITER) {
      writers_.erase(d.guid());
      return;
    }
    Writer w;
    w.dds_topic = d.topicName().to_string();
    w.dds_type = d.typeName().to_string();
    w.offered.reliability = d.m_qos.m_reliability.kind == dds::BEST_EFFORT_RELIABILITY_QOS
                                ? QoS::Reliability::kBestEffort
                                : QoS::Reliability::kReliable;
    w.offered.durability = d.m_qos.m_durability.kind == dds::VOLATILE_DURABILITY_QOS ? QoS::Durability::kVolatile
                                                                                     : QoS::Durability::kTransientLocal;
    writers_[d.guid()] = w;
  }

  std::vector<DiscoveredTopic> topics() {
    std::lock_guard<std::mutex> lock(mutex_);
    return topics_locked();
  }

  bool wait(const std::function<bool(const std::vector<DiscoveredTopic>&)>& done, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      const std::uint64_t seen = generation_;
      const auto now = topics_locked();
      lock.unlock();
      if (done(now)) return true;
      lock.lock();
      if (!changed_.wait_until(lock, deadline, [&] { return generation_ != seen; })) return false;
    }
  }

 private:
  std::vector<DiscoveredTopic> topics_locked() const {
    std::map<std::string, DiscoveredTopic> by_topic;
    for (const auto& [guid, w] : writers_) {
      if (w.dds_topic.rfind("rt/", 0) != 0) continue;  // not a ROS topic (services use rq/, rr/)
      const auto type = ros_type_name(w.dds_type);
      if (!type) continue;
      auto& t = by_topic[w.dds_topic];
      if (t.writers == 0) {
        t.topic = w.dds_topic.substr(2);
        t.ros_type = *type;
        t.offered = w.offered;
      }
      ++t.writers;
    }
    std::vector<DiscoveredTopic> out;
    for (auto& [name, t] : by_topic) out.push_back(std::move(t));
    return out;
  }

  struct Writer {
    std::string dds_topic, dds_type;
    QoS offered;
  };
  std::mutex mutex_;
  std::condition_variable changed_;
  std::uint64_t generation_ = 0;
  std::map<eprosima::fastrtps::rtps::GUID_t, Writer> writers_;
};

Context::Side Context::create_side(const std::string& name, dds::DomainParticipantListener* listener) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // get_default_participant_qos() (not PARTICIPANT_QOS_DEFAULT) keeps any XML profile the user
  // loaded through FASTRTPS_DEFAULT_PROFILES_FILE.
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name);
  qos.transport().use_builtin_transports = false;
  qos.transport().send_socket_buffer_size = config_.udp_buffer_bytes;
  qos.transport().listen_socket_buffer_size = config_.udp_buffer_bytes;

  if (config_.transport == ContextConfig::Transport::kShmAndUdp) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(config_.shm_segment_bytes);
    qos.transport().user_transports.push_back(shm);
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->sendBufferSize = config_.udp_buffer_bytes;
  udp->receiveBufferSize = config_.udp_buffer_bytes;
  if (config_.localhost_only) {
    // Only the loopback interface: unicast and multicast locators are announced and used on
    // 127.0.0.1 alone, so nothing reaches any other interface.
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
  }
  qos.transport().user_transports.push_back(udp);

  Side s;
  s.participant = factory->create_participant(static_cast<dds::DomainId_t>(config_.domain_id), qos, listener,
                                              dds::StatusMask::none());
  if (!s.participant) {
    throw std::runtime_error("DDS: cannot create a participant on domain " + std::to_string(config_.domain_id));
  }
  s.guid_prefix = s.participant->guid().guidPrefix;
  s.publisher = s.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  s.subscriber = s.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!s.publisher || !s.subscriber) {
    factory->delete_participant(s.participant);
    throw std::runtime_error("DDS: cannot create publisher/subscriber entities");
  }
  return s;
}

void Context::destroy_side(Side& s) {
  if (!s.participant) return;
  s.participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(s.participant);
  s.participant = nullptr;
}

Context::Context(const ContextConfig& config) : config_(config), notifier_(std::make_shared<Notifier>()) {
  typed_ = create_side(config_.participant_name, nullptr);
}

Context::~Context() {
  deferred_.reset();  // no deferred task runs once the participants go
  destroy_side(serialized_);
  destroy_side(typed_);
}

void Context::defer(std::function<void()> task) {
  std::lock_guard<std::mutex> lock(deferred_mutex_);
  if (!deferred_) deferred_ = std::make_unique<DeferredWork>();
  deferred_->post(std::move(task));
}

Context::Side& Context::side(Endpoints e) {
  if (e == Endpoints::kTyped) return typed_;
  std::lock_guard<std::mutex> lock(serialized_mutex_);
  if (!serialized_.participant) {
    discovery_ = std::make_unique<DiscoveryListener>();
    serialized_ = create_side(config_.participant_name + "/serialized", discovery_.get());
  }
  return serialized_;
}

void Context::note_match(const eprosima::fastrtps::rtps::GUID_t& endpoint, const eprosima::fastrtps::rtps::GUID_t& peer,
                         bool matched) {
  std::lock_guard<std::mutex> lock(matches_mutex_);
  if (matched) {
    matches_book_[endpoint].insert(peer);
  } else {
    matches_book_[endpoint].erase(peer);
  }
}

void Context::forget_endpoint(const eprosima::fastrtps::rtps::GUID_t& endpoint) {
  std::lock_guard<std::mutex> lock(matches_mutex_);
  matches_book_.erase(endpoint);
}

bool Context::endpoint_has_matched(const eprosima::fastrtps::rtps::GUID_t& endpoint,
                                   const eprosima::fastrtps::rtps::GUID_t& peer) {
  bool local = endpoint.guidPrefix == typed_.guid_prefix;
  {
    std::lock_guard<std::mutex> lock(serialized_mutex_);
    local = local || (serialized_.participant && endpoint.guidPrefix == serialized_.guid_prefix);
  }
  if (!local) return true;
  std::lock_guard<std::mutex> lock(matches_mutex_);
  const auto it = matches_book_.find(endpoint);
  return it != matches_book_.end() && it->second.count(peer) > 0;
}

std::vector<DiscoveredTopic> Context::discovered_topics() {
  side(Endpoints::kSerialized);
  return discovery_->topics();
}

bool Context::wait_for_discovery(const std::function<bool(const std::vector<DiscoveredTopic>&)>& done,
                                 std::chrono::milliseconds timeout) {
  side(Endpoints::kSerialized);
  return discovery_->wait(done, timeout);
}

std::shared_ptr<Context> Context::default_context() {
  static std::mutex mutex;
  static std::weak_ptr<Context> instance;
  std::lock_guard<std::mutex> lock(mutex);
  auto ctx = instance.lock();
  if (!ctx) {
    ctx = std::make_shared<Context>(ContextConfig::from_environment());
    instance = ctx;
  }
  return ctx;
}

dds::Topic* Context::topic(const std::string& dds_name, dds::TypeSupport type, Endpoints e) {
  Side& sd = side(e);
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = sd.topics.find(dds_name);
  if (it != sd.topics.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw std::invalid_argument("topic '" + dds_name + "' already has type " + it->second->get_type_name() +
                                  ", cannot use it with " + type.get_type_name());
    }
    return it->second;
  }
  if (type.register_type(sd.participant) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
      !sd.participant->find_type(type.get_type_name())) {
    throw std::runtime_error("DDS: cannot register type " + type.get_type_name());
  }
  dds::Topic* t = sd.participant->create_topic(dds_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("DDS: cannot create topic '" + dds_name + "'");
  sd.topics[dds_name] = t;
  return t;
}

}  // namespace mpar::rt
