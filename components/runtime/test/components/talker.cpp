// SPDX-License-Identifier: Apache-2.0
// Test component: once someone listens, publishes `count` numbered poses on `chatter`.
#include <mpar/msgs/geometry_msgs/PoseStamped.hpp>
#include <mpar/runtime/component.hpp>

namespace mpar::rt_test {

class Talker : public rt::Node {
 public:
  explicit Talker(const rt::NodeOptions& options) : rt::Node(options) {
    rt::ParameterDescriptor count_rule;
    count_rule.min = 1;
    count_ = declare_parameter<int>("count", 10, count_rule);
    rt::ParameterDescriptor period_rule;
    period_rule.min = 1;
    const auto period_ms = declare_parameter<int>("period_ms", 20, period_rule);
    // Reliable and latched, so a listener that joins late still sees every message.
    pub_ = create_publisher<geometry_msgs::msg::PoseStamped>("chatter", rt::QoS::transient_local().keep_last(100));
    timer_ = create_wall_timer(std::chrono::milliseconds(period_ms), [this] { tick(); });
  }

 private:
  void tick() {
    if (sent_ >= count_ || pub_->subscription_count() == 0) return;
    geometry_msgs::msg::PoseStamped m;
    m.header().frame_id("seq" + std::to_string(sent_));
    m.header().stamp().sec(static_cast<int32_t>(sent_));
    m.pose().position().x(static_cast<double>(sent_));
    pub_->publish(m);
    ++sent_;
  }

  std::int64_t count_ = 0;
  std::int64_t sent_ = 0;
  std::shared_ptr<rt::Publisher<geometry_msgs::msg::PoseStamped>> pub_;
  std::shared_ptr<rt::Timer> timer_;
};

}  // namespace mpar::rt_test

MPAR_REGISTER_COMPONENT(mpar::rt_test::Talker)
