#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "mpar/runtime/intra_process.hpp"
#include "mpar/runtime/notifier.hpp"

namespace mpar::rt {

/// How this process talks DDS. Read from the environment by `from_environment()`.
struct ContextConfig {
  enum class Transport { kShmAndUdp, kUdpOnly };

  int domain_id = 0;                               ///< ROS_DOMAIN_ID, 0..232
  bool localhost_only = false;                     ///< loopback + shared memory only
  Transport transport = Transport::kShmAndUdp;     ///< MPAR_TRANSPORT=default|udp
  std::uint32_t shm_segment_bytes = 32u << 20;     ///< one 1080p bgr8 image is 6.2 MB
  std::uint32_t udp_buffer_bytes = 4u << 20;
  std::string participant_name = "mpar";

  /// ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE (LOCALHOST|SUBNET|SYSTEM_DEFAULT),
  /// ROS_LOCALHOST_ONLY=1, MPAR_TRANSPORT. Throws std::invalid_argument naming the variable.
  static ContextConfig from_environment();
};

/// One DDS participant per process, shared by every node in it, plus the intra-process
/// delivery table. Nodes hold it by shared_ptr so it outlives them.
class Context {
 public:
  explicit Context(const ContextConfig& config);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  /// The process-wide context, created from the environment on first use.
  static std::shared_ptr<Context> default_context();

  const ContextConfig& config() const { return config_; }
  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }
  eprosima::fastdds::dds::Publisher* dds_publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* dds_subscriber() const { return subscriber_; }
  const eprosima::fastrtps::rtps::GuidPrefix_t& guid_prefix() const { return guid_prefix_; }
  IntraProcess& intra_process() { return intra_process_; }
  /// Woken whenever any subscription or timer of this context may have work.
  const std::shared_ptr<Notifier>& notifier() const { return notifier_; }

  /// The DDS topic for `dds_name`, created (and its type registered) on first use. Throws if
  /// the name is already used with another type.
  eprosima::fastdds::dds::Topic* topic(const std::string& dds_name, eprosima::fastdds::dds::TypeSupport type);

 private:
  ContextConfig config_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastrtps::rtps::GuidPrefix_t guid_prefix_;
  IntraProcess intra_process_;
  std::shared_ptr<Notifier> notifier_;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace mpar::rt
