// SPDX-License-Identifier: Apache-2.0
#include "mpar/runtime/node.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <mpar/msgs/rosgraph_msgs/Clock.hpp>

#include "mpar/runtime/names.hpp"

namespace mpar::rt {

namespace {

// An override may be an integer where a double is declared (YAML "2" for 2.0), and an empty
// list fits any list type.
bool convert(const ParameterValue& given, const ParameterValue& declared, ParameterValue& out) {
  if (given.index() == declared.index()) {
    out = given;
    return true;
  }
  if (std::holds_alternative<double>(declared) && std::holds_alternative<std::int64_t>(given)) {
    out = static_cast<double>(std::get<std::int64_t>(given));
    return true;
  }
  if (std::holds_alternative<std::vector<double>>(declared) &&
      std::holds_alternative<std::vector<std::int64_t>>(given)) {
    const auto& v = std::get<std::vector<std::int64_t>>(given);
    out = std::vector<double>(v.begin(), v.end());
    return true;
  }
  if (declared.index() >= 4 && std::holds_alternative<std::vector<std::string>>(given) &&
      std::get<std::vector<std::string>>(given).empty()) {
    out = declared;
    std::visit(
        [](auto& x) {
          if constexpr (!std::is_arithmetic_v<std::decay_t<decltype(x)>> &&
                        !std::is_same_v<std::decay_t<decltype(x)>, std::string>)
            x.clear();
        },
        out);
    return true;
  }
  return false;
}

std::vector<double> numbers(const ParameterValue& v) {
  if (auto p = std::get_if<std::int64_t>(&v)) return {static_cast<double>(*p)};
  if (auto p = std::get_if<double>(&v)) return {*p};
  if (auto p = std::get_if<std::vector<std::int64_t>>(&v)) return {p->begin(), p->end()};
  if (auto p = std::get_if<std::vector<double>>(&v)) return *p;
  return {};
}

}  // namespace

NodeOptions NodeOptions::from_arguments(int argc, const char* const* argv, const std::string& default_name,
                                        std::vector<std::string>* rest) {
  NodeOptions o;
  o.name = default_name;
  bool in_ros_args = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (!in_ros_args) {
      if (a == "--ros-args") {
        in_ros_args = true;
      } else if (rest) {
        rest->push_back(a);
      }
      continue;
    }
    if (a == "--") {
      in_ros_args = false;
      continue;
    }
    auto need = [&](const char* what) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string("--ros-args: '") + a + "' needs " + what);
      return argv[++i];
    };
    if (a == "-r" || a == "--remap") {
      const std::string rule = need("a rule 'from:=to'");
      const auto sep = rule.find(":=");
      if (sep == std::string::npos) throw std::invalid_argument("--ros-args: remap rule '" + rule + "' has no ':='");
      const std::string from = rule.substr(0, sep), to = rule.substr(sep + 2);
      if (from == "__node" || from == "__name") {
        o.name = to;
      } else if (from == "__ns") {
        o.namespace_ = to;
      } else {
        o.remaps[from] = to;
      }
    } else if (a == "--params-file") {
      o.parameter_files.push_back(need("a file"));
    } else if (a == "-p" || a == "--param") {
      const std::string kv = need("'name:=value'");
      const auto sep = kv.find(":=");
      if (sep == std::string::npos) throw std::invalid_argument("--ros-args: parameter '" + kv + "' has no ':='");
      o.parameter_overrides.emplace_back(kv.substr(0, sep), kv.substr(sep + 2));
    } else if (a == "--log-level") {
      need("a level");  // MPAR_LOG_LEVEL sets the threshold; accepted for ROS 2 compatibility
    } else {
      throw std::invalid_argument(
          "--ros-args: unknown argument '" + a +
          "' (known: -r from:=to, -r __node:=name, -r __ns:=/ns, --params-file F, -p name:=value)");
    }
  }
  return o;
}

namespace {

// Sim time must be current before any callback that reads it runs: /clock is applied as it
// arrives (on the publishing thread or the DDS listener's), not queued behind other callbacks,
// where a two-thread executor could run a later message's callback first.
class ClockSubscription : public Subscription<rosgraph_msgs::msg::Clock> {
 public:
  ClockSubscription(std::shared_ptr<Context> context, std::string topic, const QoS& qos, std::shared_ptr<Clock> clock,
                    Logger logger)
      : Subscription(
            std::move(context), std::move(topic), qos, [](const auto&) {}, std::move(logger)),
        clock_(std::move(clock)) {}
  void deliver(const std::shared_ptr<const void>& msg) override {
    clock_->set_sim_time(Time::from_msg(static_cast<const rosgraph_msgs::msg::Clock*>(msg.get())->clock()));
    count_delivery();
  }

 private:
  std::shared_ptr<Clock> clock_;
};

}  // namespace

Node::Node(const NodeOptions& options)
    : context_(options.context ? options.context : Context::default_context()),
      name_(options.name),
      namespace_(options.namespace_.empty() ? "/" : options.namespace_),
      remaps_(options.remaps),
      logger_("") {
  validate_node_name(name_);
  if (namespace_[0] != '/') namespace_ = "/" + namespace_;
  validate_namespace(namespace_);
  fqn_ = fully_qualified_node_name(namespace_, name_);
  logger_ = Logger(fqn_.substr(1));
  for (const auto& file : options.parameter_files) {
    for (auto& [k, v] : load_parameter_file(file, fqn_)) overrides_[k] = v;
  }
  // mpar_launch names the launch file and entry these values come from, so that an error
  // points there rather than at a command line the user never wrote.
  const char* launch_source = std::getenv("MPAR_LAUNCH_PARAMETER_SOURCE");
  const std::string source = launch_source && *launch_source ? launch_source : "command line";
  for (const auto& [k, text] : options.parameter_overrides) {
    const std::string where = source + ": node '" + fqn_ + "': parameter '" + k + "'";
    overrides_[k] = ParameterOverride{parse_parameter_value(text, where), source, false};
  }
  ParameterDescriptor sim_time;
  sim_time.description = "take time from the 'clock' topic instead of the system clock";
  sim_time.read_only = true;
  const bool sim = declare_parameter<bool>("use_sim_time", false, sim_time);
  clock_ = std::make_shared<Clock>(sim);
  if (sim) {
    // ROS 2's ClockQoS: best effort, keep last 1 (a reliable publisher matches it too).
    auto sub = std::make_shared<ClockSubscription>(context_, resolve_topic("/clock"), QoS::sensor_data().keep_last(1),
                                                   clock_, logger_);
    sub->start();
    clock_subscription_ = sub;
  }
}

Node::~Node() = default;

std::string Node::resolve_topic(const std::string& name) const {
  return resolve_topic_name(name, namespace_, name_, remaps_);
}

std::shared_ptr<SerializedPublisher> Node::create_serialized_publisher(const std::string& topic,
                                                                       const std::string& ros_type, const QoS& qos) {
  return std::make_shared<SerializedPublisher>(context_, resolve_topic(topic), ros_type, qos);
}

std::shared_ptr<SerializedSubscription> Node::create_serialized_subscription(
    const std::string& topic, const std::string& ros_type, const QoS& qos, SerializedSubscription::Callback callback) {
  auto sub = std::make_shared<SerializedSubscription>(context_, resolve_topic(topic), ros_type, qos,
                                                      std::move(callback), logger_);
  sub->start();
  add_executable(sub);
  return sub;
}

std::shared_ptr<Timer> Node::create_wall_timer(std::chrono::nanoseconds period, std::function<void()> callback) {
  if (period.count() <= 0) throw std::invalid_argument(fqn_ + ": timer period must be positive");
  auto t = std::make_shared<Timer>(period, std::move(callback), logger_, context_->notifier());
  add_executable(t);
  return t;
}

void Node::add_executable(std::shared_ptr<Executable> e) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    executables_.push_back(std::move(e));
  }
  context_->notifier()->notify();
}

std::shared_ptr<SubscriptionBase> Node::clock_subscription() const { return clock_subscription_; }

std::vector<std::shared_ptr<Executable>> Node::executables() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return executables_;
}

void Node::check_rule(const std::string& name, const ParameterValue& value, const ParameterDescriptor& d,
                      const std::string& source) const {
  const std::string where = source + ": node '" + fqn_ + "': parameter '" + name + "'";
  for (double x : numbers(value)) {
    if (std::isnan(x)) throw ParameterError(where + ": value is NaN");
    if ((d.min && x < *d.min) || (d.max && x > *d.max)) {
      std::ostringstream s;
      s << where << ": value " << parameter_value_to_string(value) << " is out of range ["
        << (d.min ? *d.min : -HUGE_VAL) << ", " << (d.max ? *d.max : HUGE_VAL) << "]";
      throw ParameterError(s.str());
    }
  }
  if (!d.choices.empty()) {
    if (auto s = std::get_if<std::string>(&value)) {
      if (std::find(d.choices.begin(), d.choices.end(), *s) == d.choices.end()) {
        std::string list;
        for (const auto& c : d.choices) list += (list.empty() ? "" : ", ") + c;
        throw ParameterError(where + ": value \"" + *s + "\" is not one of: " + list);
      }
    }
  }
}

const ParameterValue& Node::declare_erased(const std::string& name, ParameterValue default_value,
                                           const ParameterDescriptor& descriptor) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (parameters_.count(name)) throw ParameterError("node '" + fqn_ + "': parameter '" + name + "' declared twice");
  check_rule(name, default_value, descriptor, "default value");
  ParameterValue value = default_value;
  auto it = overrides_.find(name);
  if (it != overrides_.end()) {
    if (!convert(it->second.value, default_value, value)) {
      throw ParameterError(it->second.source + ": node '" + fqn_ + "': parameter '" + name + "': expected " +
                           parameter_type_name(default_value) + ", got " + parameter_type_name(it->second.value) + " " +
                           parameter_value_to_string(it->second.value));
    }
    check_rule(name, value, descriptor, it->second.source);
    if (value == default_value && it->second.source != "command line") {
      restated_defaults_.push_back(it->second.source + ": " + name);
    }
  }
  return parameters_.emplace(name, Declared{value, descriptor}).first->second.value;
}

const ParameterValue& Node::get_erased(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = parameters_.find(name);
  if (it == parameters_.end()) throw ParameterError("node '" + fqn_ + "': parameter '" + name + "' is not declared");
  return it->second.value;
}

bool Node::has_parameter(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return parameters_.count(name) > 0;
}

void Node::add_parameter_change_callback(ParameterChangeCallback callback) {
  std::lock_guard<std::mutex> set_lock(set_mutex_);
  change_callbacks_.push_back(std::move(callback));
}

Node::SetParameterResult Node::try_set_parameter(const std::string& name, const ParameterValue& value) {
  std::lock_guard<std::mutex> set_lock(set_mutex_);
  const std::string where = "set: node '" + fqn_ + "': parameter '" + name + "'";
  ParameterValue converted;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = parameters_.find(name);
    if (it == parameters_.end()) return {false, where + " is not declared"};
    if (it->second.descriptor.read_only) {
      return {false, where +
                         " is read-only: it is applied at start-up only (set it in the parameter file and "
                         "restart the node)"};
    }
    if (!convert(value, it->second.value, converted)) {
      return {false,
              where + ": expected " + parameter_type_name(it->second.value) + ", got " + parameter_type_name(value)};
    }
    try {
      check_rule(name, converted, it->second.descriptor, "set");
    } catch (const ParameterError& e) {
      return {false, e.what()};
    }
  }
  // The component sees the change before it is stored, without mutex_ held, so a callback may
  // read other parameters.
  for (const auto& callback : change_callbacks_) {
    SetParameterResult r;
    try {
      r = callback(name, converted);
    } catch (const std::exception& e) {
      r = {false, e.what()};
    }
    if (!r.successful) return {false, where + ": refused: " + r.reason};
  }
  std::lock_guard<std::mutex> lock(mutex_);
  parameters_[name].value = converted;
  return {true, ""};
}

void Node::set_parameter(const std::string& name, const ParameterValue& value) {
  const SetParameterResult r = try_set_parameter(name, value);
  if (!r.successful) throw ParameterError(r.reason);
}

std::vector<std::string> Node::overrides_equal_to_defaults() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return restated_defaults_;
}

void Node::finalize_parameters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string errors;
  for (const auto& [name, o] : overrides_) {
    if (o.wildcard || parameters_.count(name)) continue;
    errors += (errors.empty() ? "" : "\n") + o.source + ": node '" + fqn_ + "': unknown parameter '" + name + "'";
  }
  if (!errors.empty()) {
    std::string known;
    for (const auto& [name, d] : parameters_) known += (known.empty() ? "" : ", ") + name;
    throw ParameterError(errors + " (this node declares: " + known + ")");
  }
}

}  // namespace mpar::rt
