// SPDX-License-Identifier: Apache-2.0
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
  /// Readers only. Also take the samples of writers whose offer does not satisfy this request
  /// (best effort, volatile), as a best-effort volatile reader would: a camera driver's
  /// best-effort camera_info reaches a reliable subscription, while reliable writers keep
  /// reliable (and transient-local) delivery. On by default for every subscription; off means
  /// strict DDS matching.
  bool accept_best_effort = true;

  /// ROS 2 rmw_qos_profile_sensor_data: best effort, volatile, keep last 5.
  static QoS sensor_data() { return {Reliability::kBestEffort, Durability::kVolatile, History::kKeepLast, 5}; }
  /// ROS 2 rmw_qos_profile_default: reliable, volatile, keep last 10.
  static QoS reliable_default() { return {}; }
  /// tf_static / latched calibration: reliable, transient local, keep last 1.
  static QoS transient_local() { return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 1}; }

  QoS& keep_last(std::size_t n) {
    history = History::kKeepLast;
    depth = n;
    return *this;
  }
  QoS& best_effort() {
    reliability = Reliability::kBestEffort;
    return *this;
  }
  QoS& reliable() {
    reliability = Reliability::kReliable;
    return *this;
  }
  /// Strict DDS matching for a reader: writers that offer less than requested are not taken.
  QoS& strict() {
    accept_best_effort = false;
    return *this;
  }

  /// DDS request/offer rule: a best-effort offer never satisfies a reliable request, and a
  /// volatile offer never satisfies a transient-local request.
  static bool compatible(const QoS& offered, const QoS& requested) {
    if (offered.reliability == Reliability::kBestEffort && requested.reliability == Reliability::kReliable)
      return false;
    if (offered.durability == Durability::kVolatile && requested.durability == Durability::kTransientLocal)
      return false;
    return true;
  }

  /// Whether a reader with this request takes live samples of a writer offering `offered`:
  /// compatible() or, with accept_best_effort, any offer. History (transient local) is only
  /// taken from compatible writers.
  static bool accepts(const QoS& offered, const QoS& requested) {
    return requested.accept_best_effort || compatible(offered, requested);
  }
  /// A reader with this request needs a best-effort volatile companion reader to take writers
  /// that its requested reader cannot match.
  bool needs_companion() const {
    return accept_best_effort && (reliability == Reliability::kReliable || durability == Durability::kTransientLocal);
  }

  std::string to_string() const;
};

}  // namespace mpar::rt
