// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mpar/runtime/clock.hpp"
#include "mpar/runtime/context.hpp"
#include "mpar/runtime/logger.hpp"
#include "mpar/runtime/parameters.hpp"
#include "mpar/runtime/publisher.hpp"
#include "mpar/runtime/serialized.hpp"
#include "mpar/runtime/subscription.hpp"
#include "mpar/runtime/timer.hpp"

namespace rosgraph_msgs::msg {
class Clock;
}

namespace mpar::rt {

/// How a node is named, wired and configured: what `--ros-args` carries in ROS 2.
struct NodeOptions {
  std::string name;
  std::string namespace_ = "/";
  std::map<std::string, std::string> remaps;  ///< from -> to, both expanded in the node's namespace
  std::vector<std::string> parameter_files;   ///< ROS 2 parameter YAML files, in order
  std::vector<std::pair<std::string, std::string>> parameter_overrides;  ///< name, YAML value text
  std::shared_ptr<Context> context;                                      ///< null: the process-wide context

  /// Parses ROS 2 style arguments after `--ros-args` (until `--`): `-r __node:=n`,
  /// `-r __ns:=/ns`, `-r from:=to`, `--params-file f`, `-p name:=value`. Throws
  /// std::invalid_argument on anything else. Arguments before `--ros-args` are left in `rest`.
  static NodeOptions from_arguments(int argc, const char* const* argv, const std::string& default_name,
                                    std::vector<std::string>* rest = nullptr);
};

/// A named participant in the computation graph with publishers, subscriptions, timers,
/// parameters, a logger and a clock. Components derive from it.
class Node {
 public:
  explicit Node(const NodeOptions& options);
  virtual ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return name_; }
  const std::string& get_namespace() const { return namespace_; }
  const std::string& fully_qualified_name() const { return fqn_; }
  const Logger& logger() const { return logger_; }
  const std::shared_ptr<Context>& context() const { return context_; }
  Time now() const { return clock_->now(); }
  const std::shared_ptr<Clock>& clock() const { return clock_; }

  /// Resolves a topic name against this node's namespace and remaps.
  std::string resolve_topic(const std::string& name) const;

  template <class T>
  std::shared_ptr<Publisher<T>> create_publisher(const std::string& topic, const QoS& qos) {
    return std::make_shared<Publisher<T>>(context_, resolve_topic(topic), qos);
  }

  template <class T>
  std::shared_ptr<Subscription<T>> create_subscription(const std::string& topic, const QoS& qos,
                                                       typename Subscription<T>::Callback callback) {
    auto sub = std::make_shared<Subscription<T>>(context_, resolve_topic(topic), qos, std::move(callback), logger_);
    sub->start();
    add_executable(sub);
    return sub;
  }

  /// Serialized endpoints for a type known only by name (recorder, player).
  std::shared_ptr<SerializedPublisher> create_serialized_publisher(const std::string& topic,
                                                                   const std::string& ros_type, const QoS& qos);
  std::shared_ptr<SerializedSubscription> create_serialized_subscription(const std::string& topic,
                                                                         const std::string& ros_type, const QoS& qos,
                                                                         SerializedSubscription::Callback callback);

  std::shared_ptr<Timer> create_wall_timer(std::chrono::nanoseconds period, std::function<void()> callback);

  /// Declares a parameter and returns its value: the override from a parameter file or the
  /// command line if there is one, else `default_value`. Throws ParameterError (naming the
  /// source, the node and the key) for a wrong type or a value outside the descriptor's rule.
  template <class T>
  T declare_parameter(const std::string& name, const T& default_value, const ParameterDescriptor& descriptor = {}) {
    return std::get<Stored<T>>(declare_erased(name, ParameterValue(Stored<T>(default_value)), descriptor));
  }
  /// declare_parameter for a value whose type is known only at run time (parameter tables).
  ParameterValue declare_parameter_value(const std::string& name, const ParameterValue& default_value,
                                         const ParameterDescriptor& descriptor = {}) {
    return declare_erased(name, default_value, descriptor);
  }
  /// The current value of a declared parameter, whatever its type.
  ParameterValue get_parameter_value(const std::string& name) const { return get_erased(name); }
  template <class T>
  T get_parameter(const std::string& name) const {
    return std::get<Stored<T>>(get_erased(name));
  }
  /// Outcome of a run-time parameter change (as rcl_interfaces/SetParametersResult).
  struct SetParameterResult {
    bool successful = false;
    std::string reason;  ///< why it was refused: names the node, the parameter and the rule
  };
  /// Asked before a run-time change of a writable parameter is stored: return successful = false
  /// with a reason to refuse it (the value stays), true to accept (the component has applied it).
  using ParameterChangeCallback =
      std::function<SetParameterResult(const std::string& name, const ParameterValue& value)>;
  /// Adds a callback for run-time changes; every callback must accept for a change to be stored.
  void add_parameter_change_callback(ParameterChangeCallback callback);
  /// Changes a declared parameter at run time: refused (with the reason) when it is not
  /// declared, read-only, of another type, outside its rule, or refused by a change callback.
  /// Changes are serialised; callbacks run on the caller's thread.
  SetParameterResult try_set_parameter(const std::string& name, const ParameterValue& value);
  /// As try_set_parameter, but throws ParameterError with the reason on refusal.
  void set_parameter(const std::string& name, const ParameterValue& value);
  bool has_parameter(const std::string& name) const;

  /// Parameters whose value from a parameter file equals the declared default, as
  /// "<file>: <name>": a shipped file should set only what differs from the defaults (which
  /// live in the settings structs), so that a default is written in one place.
  std::vector<std::string> overrides_equal_to_defaults() const;

  /// Throws ParameterError if a parameter file or the command line set a key this node never
  /// declared. Containers and standalone executables call it right after construction.
  void finalize_parameters() const;

  /// The /clock subscription under use_sim_time (applied on arrival, not executed), else null.
  std::shared_ptr<SubscriptionBase> clock_subscription() const;

  /// Every subscription and timer of this node, for executors.
  std::vector<std::shared_ptr<Executable>> executables() const;

 protected:
  void add_executable(std::shared_ptr<Executable> e);

 private:
  // int parameters are stored as int64, like ROS 2.
  template <class T>
  using Stored = std::conditional_t<std::is_same_v<T, int>, std::int64_t, T>;

  const ParameterValue& declare_erased(const std::string& name, ParameterValue default_value,
                                       const ParameterDescriptor& descriptor);
  const ParameterValue& get_erased(const std::string& name) const;
  void check_rule(const std::string& name, const ParameterValue& value, const ParameterDescriptor& descriptor,
                  const std::string& source) const;

  std::shared_ptr<Context> context_;
  std::string name_;
  std::string namespace_;
  std::string fqn_;
  std::map<std::string, std::string> remaps_;
  Logger logger_;
  std::shared_ptr<Clock> clock_;
  std::map<std::string, ParameterOverride> overrides_;
  struct Declared {
    ParameterValue value;
    ParameterDescriptor descriptor;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Declared> parameters_;
  std::vector<std::string> restated_defaults_;
  std::mutex set_mutex_;  // one run-time change at a time, callbacks included (held before mutex_)
  std::vector<ParameterChangeCallback> change_callbacks_;
  std::vector<std::shared_ptr<Executable>> executables_;
  std::shared_ptr<Subscription<rosgraph_msgs::msg::Clock>> clock_subscription_;
};

}  // namespace mpar::rt
