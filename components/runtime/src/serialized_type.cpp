// SPDX-License-Identifier: Apache-2.0
#include "serialized_type.hpp"

#include "mpar/runtime/discard.hpp"

#include <cstring>
#include <stdexcept>

namespace mpar::rt {

std::string dds_type_name(const std::string& ros_type) {
  const auto first = ros_type.find('/');
  const auto last = ros_type.rfind('/');
  if (first == std::string::npos || first == 0 || last != first + 4 || ros_type.compare(first, 5, "/msg/") != 0 ||
      last + 1 >= ros_type.size()) {
    throw std::invalid_argument("type name '" + ros_type + "' is not of the form pkg/msg/Type");
  }
  return ros_type.substr(0, first) + "::msg::dds_::" + ros_type.substr(last + 1) + "_";
}

std::optional<std::string> ros_type_name(const std::string& dds_type) {
  const std::string mid = "::msg::dds_::";
  const auto pos = dds_type.find(mid);
  if (pos == std::string::npos || pos == 0 || dds_type.size() < pos + mid.size() + 2 || dds_type.back() != '_') {
    return std::nullopt;
  }
  const std::string type = dds_type.substr(pos + mid.size(), dds_type.size() - pos - mid.size() - 1);
  if (type.find(':') != std::string::npos) return std::nullopt;
  return dds_type.substr(0, pos) + "/msg/" + type;
}

SerializedPubSubType::SerializedPubSubType(const std::string& dds_type) {
  setName(dds_type.c_str());
  // Sizes are dynamic (the runtime's endpoints use dynamic reusable payload memory); this is
  // only the initial reservation.
  m_typeSize = 4096;
  m_isGetKeyDefined = false;
}

bool SerializedPubSubType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto& msg = *static_cast<const SerializedMessage*>(data);
  if (msg.data.size() < 4 || msg.data.size() > payload->max_size) return false;
  std::memcpy(payload->data, msg.data.data(), msg.data.size());
  payload->length = static_cast<std::uint32_t>(msg.data.size());
  // Byte 1 of the encapsulation header: 0x00 CDR big endian, 0x01 CDR little endian.
  payload->encapsulation = (msg.data[1] & 0x01) != 0 ? CDR_LE : CDR_BE;
  return true;
}

bool SerializedPubSubType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  if (discarding_sample()) return true;
  auto& msg = *static_cast<SerializedMessage*>(data);
  msg.data.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> SerializedPubSubType::getSerializedSizeProvider(void* data) {
  return [data] { return static_cast<uint32_t>(static_cast<const SerializedMessage*>(data)->data.size()); };
}

void* SerializedPubSubType::createData() { return new SerializedMessage(); }

void SerializedPubSubType::deleteData(void* data) { delete static_cast<SerializedMessage*>(data); }

bool SerializedPubSubType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace mpar::rt
