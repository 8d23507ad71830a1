// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "mpar/runtime/qos.hpp"

namespace mpar::rt {

/// A subscription seen by the intra-process table: it takes type-erased shared messages.
class IntraProcessSink {
 public:
  virtual ~IntraProcessSink() = default;
  virtual const std::string& ros_type() const = 0;
  virtual const QoS& qos() const = 0;
  /// Queues the message (the very object the publisher gave, never a copy).
  virtual void deliver(const std::shared_ptr<const void>& msg) = 0;
};

/// Transient-local publishers keep their last messages for late local subscribers.
class IntraProcessSource {
 public:
  virtual ~IntraProcessSource() = default;
  virtual const std::string& ros_type() const = 0;
  virtual const QoS& qos() const = 0;
  virtual std::vector<std::shared_ptr<const void>> latched() const = 0;
};

/// Topic -> local subscriptions (and publishers) of this process.
class IntraProcess {
 public:
  void add_sink(const std::string& topic, const std::shared_ptr<IntraProcessSink>& sink);
  void remove_sink(const std::string& topic, const IntraProcessSink* sink);
  void add_source(const std::string& topic, const IntraProcessSource* source);
  void remove_source(const std::string& topic, const IntraProcessSource* source);

  /// Live sinks of `topic` that accept a message of `type` offered with `offered` QoS.
  std::vector<std::shared_ptr<IntraProcessSink>> sinks(const std::string& topic, const std::string& type,
                                                       const QoS& offered);
  std::size_t sink_count(const std::string& topic);
  /// Local publishers of `topic` with `type` whose offer satisfies `requested`.
  std::size_t source_count(const std::string& topic, const std::string& type, const QoS& requested);

 private:
  std::mutex mutex_;
  std::map<std::string, std::vector<std::weak_ptr<IntraProcessSink>>> sinks_;
  std::map<std::string, std::vector<const IntraProcessSource*>> sources_;
};

}  // namespace mpar::rt
