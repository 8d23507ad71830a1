#include "mpar/runtime/context.hpp"

#include <cstdlib>
#include <stdexcept>

#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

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

Context::Context(const ContextConfig& config) : config_(config), notifier_(std::make_shared<Notifier>()) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // get_default_participant_qos() (not PARTICIPANT_QOS_DEFAULT) keeps any XML profile the user
  // loaded through FASTRTPS_DEFAULT_PROFILES_FILE.
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(config_.participant_name);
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

  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(config_.domain_id), qos);
  if (!participant_) {
    throw std::runtime_error("DDS: cannot create a participant on domain " + std::to_string(config_.domain_id));
  }
  guid_prefix_ = participant_->guid().guidPrefix;
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    factory->delete_participant(participant_);
    throw std::runtime_error("DDS: cannot create publisher/subscriber entities");
  }
}

Context::~Context() {
  if (participant_) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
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

dds::Topic* Context::topic(const std::string& dds_name, dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = topics_.find(dds_name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw std::invalid_argument("topic '" + dds_name + "' already has type " + it->second->get_type_name() +
                                  ", cannot use it with " + type.get_type_name());
    }
    return it->second;
  }
  if (type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
      !participant_->find_type(type.get_type_name())) {
    throw std::runtime_error("DDS: cannot register type " + type.get_type_name());
  }
  dds::Topic* t = participant_->create_topic(dds_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("DDS: cannot create topic '" + dds_name + "'");
  topics_[dds_name] = t;
  return t;
}

}  // namespace mpar::rt
