// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/serialized.hpp"

#include "serialized_type.hpp"

namespace mpar::rt {
namespace dds = eprosima::fastdds::dds;

SerializedPublisher::SerializedPublisher(std::shared_ptr<Context> context, std::string topic,
                                         const std::string& ros_type, const QoS& qos)
    : PublisherBase(std::move(context), std::move(topic), ros_type,
                    dds::TypeSupport(new SerializedPubSubType(dds_type_name(ros_type))), qos, Endpoints::kSerialized) {}

SerializedSubscription::SerializedSubscription(std::shared_ptr<Context> context, std::string topic,
                                               const std::string& ros_type, const QoS& qos, Callback callback,
                                               Logger logger)
    : SubscriptionBase(std::move(context), std::move(topic), ros_type,
                       dds::TypeSupport(new SerializedPubSubType(dds_type_name(ros_type))), qos, std::move(logger),
                       Endpoints::kSerialized),
      callback_(std::move(callback)) {}

std::shared_ptr<void> SerializedSubscription::take_one(dds::DataReader* reader, dds::SampleInfo& info) {
  auto msg = std::make_shared<SerializedMessage>();
  if (reader->take_next_sample(msg.get(), &info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) return nullptr;
  return msg;
}

}  // namespace mpar::rt
