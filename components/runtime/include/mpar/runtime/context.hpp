// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "mpar/runtime/intra_process.hpp"
#include "mpar/runtime/notifier.hpp"
#include "mpar/runtime/qos.hpp"

namespace mpar::rt {

class DeferredWork;

/// How this process talks DDS. Read from the environment by `from_environment()`.
struct ContextConfig {
  enum class Transport { kShmAndUdp, kUdpOnly };

  int domain_id = 0;                            ///< ROS_DOMAIN_ID, 0..232
  bool localhost_only = false;                  ///< loopback + shared memory only
  Transport transport = Transport::kShmAndUdp;  ///< MPAR_TRANSPORT=default|udp
  std::uint32_t shm_segment_bytes = 32u << 20;  ///< one 1080p bgr8 image is 6.2 MB
  std::uint32_t udp_buffer_bytes = 4u << 20;
  std::string participant_name = "mpar";

  /// ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE (LOCALHOST|SUBNET|SYSTEM_DEFAULT),
  /// ROS_LOCALHOST_ONLY=1, MPAR_TRANSPORT. Throws std::invalid_argument naming the variable.
  static ContextConfig from_environment();
};

/// Which participant an endpoint lives on. Typed endpoints share the process's participant and
/// the intra-process table. Serialized endpoints (recorders, players) carry bytes under the real
/// type's DDS name, which a participant can register only once, so they get a participant of
/// their own: to the typed endpoints of this process they are just another DDS peer.
enum class Endpoints { kTyped, kSerialized };

/// A topic some writer offers, as discovery reports it.
struct DiscoveredTopic {
  std::string topic;     ///< ROS name, e.g. "/camera/image_raw"
  std::string ros_type;  ///< e.g. "sensor_msgs/msg/Image"
  QoS offered;           ///< reliability and durability of the first writer seen (depth: 10)
  std::size_t writers = 0;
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
  eprosima::fastdds::dds::DomainParticipant* participant() const { return typed_.participant; }
  eprosima::fastdds::dds::Publisher* dds_publisher(Endpoints e = Endpoints::kTyped) { return side(e).publisher; }
  eprosima::fastdds::dds::Subscriber* dds_subscriber(Endpoints e = Endpoints::kTyped) { return side(e).subscriber; }
  const eprosima::fastrtps::rtps::GuidPrefix_t& guid_prefix(Endpoints e = Endpoints::kTyped) {
    return side(e).guid_prefix;
  }
  IntraProcess& intra_process() { return intra_process_; }
  /// Woken whenever any subscription or timer of this context may have work.
  const std::shared_ptr<Notifier>& notifier() const { return notifier_; }

  /// The DDS topic for `dds_name`, created (and its type registered) on first use. Throws if
  /// the name is already used with another type.
  eprosima::fastdds::dds::Topic* topic(const std::string& dds_name, eprosima::fastdds::dds::TypeSupport type,
                                       Endpoints e = Endpoints::kTyped);

  /// Endpoints (readers and writers) of this process report their matches here (listeners).
  void note_match(const eprosima::fastrtps::rtps::GUID_t& endpoint, const eprosima::fastrtps::rtps::GUID_t& peer,
                  bool matched);
  void forget_endpoint(const eprosima::fastrtps::rtps::GUID_t& endpoint);
  /// False while `endpoint`, a reader or writer of this process, has not matched `peer` yet; true
  /// for endpoints of other processes. Discovery is asymmetric: a writer can match a reader
  /// before the reader accepts its samples (best-effort samples sent in that gap are lost), and a
  /// reader can match a writer that does not write to it yet.
  bool endpoint_has_matched(const eprosima::fastrtps::rtps::GUID_t& endpoint,
                            const eprosima::fastrtps::rtps::GUID_t& peer);

  /// Runs `task` on this context's worker thread (started on first use): DDS entities must not
  /// be created inside a DDS listener callback. Tasks still queued at destruction are dropped.
  void defer(std::function<void()> task);

  /// Every ROS topic with at least one writer anywhere on the domain (this process included),
  /// as discovery has reported so far; sorted by topic. Discovery starts on the first call.
  std::vector<DiscoveredTopic> discovered_topics();
  /// Calls `done` with the discovered topics now and after every discovery event until it
  /// returns true (then true) or `timeout` passes (then false).
  bool wait_for_discovery(const std::function<bool(const std::vector<DiscoveredTopic>&)>& done,
                          std::chrono::milliseconds timeout);

 private:
  struct Side {
    eprosima::fastdds::dds::DomainParticipant* participant = nullptr;
    eprosima::fastdds::dds::Publisher* publisher = nullptr;
    eprosima::fastdds::dds::Subscriber* subscriber = nullptr;
    eprosima::fastrtps::rtps::GuidPrefix_t guid_prefix;
    std::map<std::string, eprosima::fastdds::dds::Topic*> topics;
  };
  class DiscoveryListener;
  std::unique_ptr<DeferredWork> deferred_;
  std::mutex deferred_mutex_;

  Side& side(Endpoints e);
  Side create_side(const std::string& name, eprosima::fastdds::dds::DomainParticipantListener* listener);
  void destroy_side(Side& s);

  ContextConfig config_;
  Side typed_;
  std::mutex serialized_mutex_;  // creation of serialized_
  Side serialized_;
  std::unique_ptr<DiscoveryListener> discovery_;
  IntraProcess intra_process_;
  std::shared_ptr<Notifier> notifier_;
  std::mutex topics_mutex_;
  std::mutex matches_mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::set<eprosima::fastrtps::rtps::GUID_t>> matches_book_;
};

}  // namespace mpar::rt
