// SPDX-License-Identifier: Apache-2.0
#pragma once
// A DDS type that carries SerializedMessage bytes under another type's name, so generic
// publishers and subscriptions match the typed endpoints of that type.
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "mpar/runtime/serialized_message.hpp"

namespace mpar::rt {

class SerializedPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit SerializedPubSubType(const std::string& dds_type);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

}  // namespace mpar::rt
