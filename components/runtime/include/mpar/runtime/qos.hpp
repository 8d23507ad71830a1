#pragma once

#include <cstddef>
#include <string>

namespace mpar::rt {

/// The subset of DDS QoS that ROS 2 profiles use. Defaults are ROS 2's "default" profile.
struct QoS {
  enum class Reliability { kReliable, kBestEffort };
  enum class Durability { kVolatile, kTransientLocal };
  enum class History { kKeepLast, kKeepAll };

  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  std::size_t depth = 10;

  /// ROS 2 rmw_qos_profile_sensor_data: best effort, volatile, keep last 5.
  static QoS sensor_data() { return {Reliability::kBestEffort, Durability::kVolatile, History::kKeepLast, 5}; }
  /// ROS 2 rmw_qos_profile_default: reliable, volatile, keep last 10.
  static QoS reliable_default() { return {}; }
  /// tf_static / latched calibration: reliable, transient local, keep last 1.
  static QoS transient_local() { return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 1}; }

  QoS& keep_last(std::size_t n) { history = History::kKeepLast; depth = n; return *this; }
  QoS& best_effort() { reliability = Reliability::kBestEffort; return *this; }
  QoS& reliable() { reliability = Reliability::kReliable; return *this; }

  /// DDS request/offer rule: a best-effort offer never satisfies a reliable request, and a
  /// volatile offer never satisfies a transient-local request.
  static bool compatible(const QoS& offered, const QoS& requested) {
    if (offered.reliability == Reliability::kBestEffort && requested.reliability == Reliability::kReliable) return false;
    if (offered.durability == Durability::kVolatile && requested.durability == Durability::kTransientLocal) return false;
    return true;
  }

  std::string to_string() const;
};

}  // namespace mpar::rt
