// SPDX-License-Identifier: Apache-2.0
#pragma once

namespace mpar::rt {

/// Maps a generated message type to its Fast DDS PubSubType and its ROS name
/// ("sensor_msgs/msg/Image"). Specialised for every IDL type by <mpar/msgs/<pkg>/<Type>.hpp>.
template <class T>
struct TypeSupport;

}  // namespace mpar::rt

#define MPAR_DECLARE_TYPE_SUPPORT(PKG, TYPE)                               \
  namespace mpar::rt {                                                     \
  template <>                                                              \
  struct TypeSupport<::PKG::msg::TYPE> {                                   \
    using PubSubType = ::PKG::msg::TYPE##PubSubType;                       \
    static constexpr const char* ros_name() { return #PKG "/msg/" #TYPE; } \
  };                                                                       \
  }
