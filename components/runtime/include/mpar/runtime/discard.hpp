// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

namespace mpar::rt {

/// True on this thread while a reader takes a sample only to drop it (a companion reader's copy
/// of a sample that its requested reader delivers): deserialising a 6 MB image for nothing
/// would cost milliseconds on the DDS receive thread.
bool& discarding_sample();

/// Marks the current thread as discarding for its lifetime.
class DiscardScope {
 public:
  DiscardScope() { discarding_sample() = true; }
  ~DiscardScope() { discarding_sample() = false; }
  DiscardScope(const DiscardScope&) = delete;
  DiscardScope& operator=(const DiscardScope&) = delete;
};

/// A generated PubSubType whose deserialize does nothing while the thread is discarding.
template <class Base>
class DiscardablePubSubType : public Base {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (discarding_sample()) return true;
    return Base::deserialize(payload, data);
  }
};

}  // namespace mpar::rt
