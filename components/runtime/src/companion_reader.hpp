// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>

#include <fastdds/rtps/common/Guid.h>

namespace mpar::rt {

/// A subscription that requests reliable (or transient-local) delivery also takes samples from
/// writers that offer less, the way a best-effort subscriber would: it owns a second, best-effort
/// volatile DDS reader, its *companion*, which delivers only what the requested reader cannot
/// match. So a camera driver that publishes camera_info best effort reaches a reliable
/// subscription, and a reliable writer still gets reliable delivery.
///
/// Writers count subscriptions, not readers: a companion must not count twice. It is marked in
/// the one place a matched writer sees, its GUID. A companion's entity key is its requested
/// reader's key plus kCompanionKeyOffset (Fast DDS numbers user endpoints 1, 2, 3, ... per
/// participant, so keys at and above the offset are never taken by ordinary endpoints of a
/// process that creates fewer than 16384 of them).
inline constexpr std::uint32_t kCompanionKeyOffset = 0x4000;
inline constexpr std::uint32_t kCompanionKeyEnd = 0x8000;  // Fast DDS takes a user entity id as int16

/// The 24-bit entity key of an endpoint GUID.
inline std::uint32_t entity_key(const eprosima::fastrtps::rtps::GUID_t& guid) {
  const auto& v = guid.entityId.value;
  return (std::uint32_t{v[0]} << 16) | (std::uint32_t{v[1]} << 8) | std::uint32_t{v[2]};
}

/// The entity id to give the companion of the reader `requested`, or nothing when the
/// requested reader's key leaves no room below kCompanionKeyEnd.
inline std::optional<std::int16_t> companion_entity_id(const eprosima::fastrtps::rtps::GUID_t& requested) {
  const std::uint32_t key = entity_key(requested) + kCompanionKeyOffset;
  if (key >= kCompanionKeyEnd) return std::nullopt;
  return static_cast<std::int16_t>(key);
}

/// For a matched reader that is a companion, the GUID of the requested reader it belongs to.
inline std::optional<eprosima::fastrtps::rtps::GUID_t> companion_sibling(
    const eprosima::fastrtps::rtps::GUID_t& reader) {
  const std::uint32_t key = entity_key(reader);
  if (key < kCompanionKeyOffset || key >= kCompanionKeyEnd) return std::nullopt;
  eprosima::fastrtps::rtps::GUID_t sibling = reader;
  const std::uint32_t k = key - kCompanionKeyOffset;
  sibling.entityId.value[0] = static_cast<eprosima::fastrtps::rtps::octet>(k >> 16);
  sibling.entityId.value[1] = static_cast<eprosima::fastrtps::rtps::octet>(k >> 8);
  sibling.entityId.value[2] = static_cast<eprosima::fastrtps::rtps::octet>(k);
  return sibling;
}

}  // namespace mpar::rt
