// SPDX-License-Identifier: Apache-2.0
#pragma once
// `offered_qos_profiles` channel metadata as rosbag2 writes it: a YAML sequence of profiles.

#include <cstdint>
#include <string>
#include <vector>

namespace mpar::bag {

/// Values as in rmw (rmw_qos_*_policy_e): 0 system default, 1 keep_last/reliable/transient_local,
/// 2 keep_all/best_effort/volatile, 3 unknown.
struct QosProfile {
  enum class History : int { kSystemDefault = 0, kKeepLast = 1, kKeepAll = 2, kUnknown = 3 };
  enum class Reliability : int { kSystemDefault = 0, kReliable = 1, kBestEffort = 2, kUnknown = 3 };
  enum class Durability : int { kSystemDefault = 0, kTransientLocal = 1, kVolatile = 2, kUnknown = 3 };
  enum class Liveliness : int { kSystemDefault = 0, kAutomatic = 1, kManualByTopic = 3, kUnknown = 4 };

  History history = History::kKeepLast;
  uint32_t depth = 10;
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  Liveliness liveliness = Liveliness::kAutomatic;
  /// Infinite durations are written as rosbag2 writes RMW_DURATION_INFINITE.
  int64_t deadline_ns = -1;
  int64_t lifespan_ns = -1;
  int64_t liveliness_lease_duration_ns = -1;
  bool avoid_ros_namespace_conventions = false;

  /// The ROS 2 profiles MPAR's writers use (docs/wire_contract.md, docs/qos.md).
  static QosProfile sensor_data();      ///< best effort, volatile, keep-last 5
  static QosProfile default_profile();  ///< reliable, volatile, keep-last 10
  static QosProfile latched();          ///< reliable, transient-local, keep-last 1
};

/// kNumeric: Humble/Iron form (enum values as integers); kNamed: Jazzy and later (lower-case
/// names). Jazzy reads both, Humble/Iron only kNumeric, hence the default.
enum class QosYamlStyle { kNumeric, kNamed };

/// Parses `offered_qos_profiles` metadata in either style (what rosbag2 Humble…Jazzy and we
/// write). Reads history, depth, reliability and durability; other keys are accepted and left at
/// their defaults. Returns an empty vector with `error` set on malformed YAML or unknown values.
std::vector<QosProfile> qos_profiles_from_yaml(const std::string& yaml, std::string* error = nullptr);

std::string qos_profiles_to_yaml(const std::vector<QosProfile>& profiles, QosYamlStyle style = QosYamlStyle::kNumeric);

}  // namespace mpar::bag
