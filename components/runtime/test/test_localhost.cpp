// SPDX-License-Identifier: Apache-2.0
// With ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (set for every test by CMake) the participant
// must announce loopback and shared-memory locators only. An observer participant discovers
// ours and inspects what it announced.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <mpar/runtime/context.hpp>

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

class Observer : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard<std::mutex> l(m);
    const auto& p = info.info;
    seen.push_back({p.m_guid.guidPrefix,
                    {p.metatraffic_locators.unicast.begin(), p.metatraffic_locators.unicast.end()},
                    {p.metatraffic_locators.multicast.begin(), p.metatraffic_locators.multicast.end()},
                    {p.default_locators.unicast.begin(), p.default_locators.unicast.end()},
                    {p.default_locators.multicast.begin(), p.default_locators.multicast.end()}});
    cv.notify_all();
  }
  std::mutex m;
  std::condition_variable cv;
  struct Announced {
    rtps::GuidPrefix_t prefix;
    std::vector<rtps::Locator_t> meta_unicast, meta_multicast, default_unicast, default_multicast;
  };
  std::vector<Announced> seen;
};

std::string describe(const rtps::Locator_t& l) {
  if (l.kind == LOCATOR_KIND_SHM) return "shm";
  return rtps::IPLocator::toIPv4string(l) + ":" + std::to_string(l.port);
}

void expect_loopback_unicast(const std::vector<rtps::Locator_t>& list, const char* what) {
  for (const auto& l : list) {
    const bool ok =
        l.kind == LOCATOR_KIND_SHM || (l.kind == LOCATOR_KIND_UDPv4 && rtps::IPLocator::toIPv4string(l) == "127.0.0.1");
    EXPECT_TRUE(ok) << what << " announces " << describe(l);
  }
}

}  // namespace

TEST(Localhost, EnvironmentSelectsLocalhostOnly) {
  const auto config = mpar::rt::ContextConfig::from_environment();
  EXPECT_TRUE(config.localhost_only) << "tests must run with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST";
}

TEST(Localhost, ParticipantAnnouncesOnlyLoopbackAndSharedMemory) {
  auto context = mpar::rt::Context::default_context();
  ASSERT_TRUE(context->config().localhost_only);

  // The observer itself is loopback-only too.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  qos.transport().user_transports.push_back(udp);
  Observer observer;
  auto* participant =
      factory->create_participant(static_cast<fdds::DomainId_t>(context->config().domain_id), qos, &observer);
  ASSERT_NE(participant, nullptr);

  Observer::Announced ours;
  bool found = false;
  {
    std::unique_lock<std::mutex> l(observer.m);
    found = observer.cv.wait_for(l, 20s, [&] {
      for (auto& a : observer.seen) {
        if (a.prefix == context->guid_prefix()) {
          ours = a;
          return true;
        }
      }
      return false;
    });
  }
  factory->delete_participant(participant);
  ASSERT_TRUE(found) << "observer did not discover the mpar participant";

  expect_loopback_unicast(ours.meta_unicast, "metatraffic unicast");
  expect_loopback_unicast(ours.default_unicast, "default unicast");
  EXPECT_FALSE(ours.meta_unicast.empty());
  // Multicast locators are group addresses; with the loopback whitelist they are sent through
  // lo only. Anything but the RTPS default group would be a surprise.
  for (const auto& l : ours.meta_multicast) {
    EXPECT_EQ(rtps::IPLocator::toIPv4string(l), "239.255.0.1") << describe(l);
  }
  for (const auto& l : ours.default_multicast) ADD_FAILURE() << "default multicast " << describe(l);
}
