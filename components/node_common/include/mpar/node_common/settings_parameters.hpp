// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include <mpar/params/param_table.hpp>
#include <mpar/runtime/node.hpp>

namespace mpar::node_common {

/// rt::ParameterValue and params::Value have the same alternatives in the same order.
inline params::Value to_params_value(const rt::ParameterValue& v) {
  return std::visit([](const auto& x) { return params::Value(x); }, v);
}
inline rt::ParameterValue to_runtime_value(const params::Value& v) {
  return std::visit([](const auto& x) { return rt::ParameterValue(x); }, v);
}

/// The descriptor a node declares for one table row: the rule, the unit in the description, and
/// read-only unless the field may change while running.
rt::ParameterDescriptor descriptor_of(const params::Rule& rule);

/// A settings struct S read from a node's parameters through S's table (params/param_table.hpp):
/// construction declares every field (name = prefix + field name, default from `defaults`),
/// takes the values from the parameter files and the command line, and validates the result with
/// S::validate (throws rt::ParameterError or std::invalid_argument naming the node and the rule).
/// Fields marked live() can then be changed with Node::try_set_parameter: the new settings are
/// validated as a whole and handed to the on_change callback before the change is accepted;
/// every other field is read-only. Keep this object as long as the node (it is the node's
/// change callback).
template <class S>
class SettingsParameters {
 public:
  SettingsParameters(rt::Node& node, const params::Table<S>& table, std::string prefix = "", const S& defaults = S{})
      : table_(table), prefix_(std::move(prefix)), source_("node '" + node.fully_qualified_name() + "'") {
    S s = defaults;
    for (const auto& f : table_) {
      const rt::ParameterValue value =
          node.declare_parameter_value(prefix_ + f.name, to_runtime_value(f.get(defaults)), descriptor_of(f));
      set_field(f, s, value);
    }
    s.validate(source_);
    state_ = std::make_shared<State>();
    state_->settings = std::move(s);
    node.add_parameter_change_callback(
        [this](const std::string& name, const rt::ParameterValue& value) { return on_set(name, value); });
  }
  SettingsParameters(const SettingsParameters&) = delete;
  SettingsParameters& operator=(const SettingsParameters&) = delete;

  /// The settings now (live fields reflect accepted run-time changes).
  S current() const {
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->settings;
  }
  /// Applies accepted changes to the component; an exception it throws refuses the change.
  /// `apply` runs with this object's lock held: it must not call current(), and the component
  /// must not call current() while holding a lock that `apply` takes (that would deadlock).
  void on_change(std::function<void(const S&)> apply) {
    std::lock_guard<std::mutex> lock(state_->mutex);
    state_->apply = std::move(apply);
  }

 private:
  struct State {
    mutable std::mutex mutex;
    S settings;
    std::function<void(const S&)> apply;
  };

  void set_field(const params::Field<S>& f, S& s, const rt::ParameterValue& value) const {
    try {
      f.set(s, to_params_value(value));
    } catch (const std::invalid_argument& e) {
      throw rt::ParameterError(source_ + ": parameter '" + prefix_ + f.name + "': " + e.what());
    }
  }

  rt::Node::SetParameterResult on_set(const std::string& name, const rt::ParameterValue& value) {
    if (name.compare(0, prefix_.size(), prefix_) != 0) return {true, ""};
    const params::Field<S>* f = params::find(table_, name.substr(prefix_.size()));
    if (!f) return {true, ""};  // another table's parameter
    if (f->change != params::Change::live) return {false, "it is applied at start-up only"};
    std::lock_guard<std::mutex> lock(state_->mutex);
    S next = state_->settings;
    try {
      set_field(*f, next, value);
      next.validate(source_);
      if (state_->apply) state_->apply(next);
    } catch (const std::exception& e) {
      return {false, e.what()};
    }
    state_->settings = std::move(next);
    return {true, ""};
  }

  const params::Table<S>& table_;
  std::string prefix_;
  std::string source_;
  std::shared_ptr<State> state_;
};

}  // namespace mpar::node_common
